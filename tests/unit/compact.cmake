# compact unit tests
