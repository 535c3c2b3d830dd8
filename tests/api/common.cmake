# common API tests
