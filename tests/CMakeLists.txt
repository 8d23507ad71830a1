# Integration and recorded-topic tests.
