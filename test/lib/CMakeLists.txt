# Tests of lib/ and the apps.
