hello, not XML
