# API unit tests
