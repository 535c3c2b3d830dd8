# end-to-end tests against a real daemon
