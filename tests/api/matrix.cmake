# matrix API tests
