# network API tests
