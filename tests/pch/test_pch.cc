// Builds tests/pch/test_pch.h's precompiled header, which every test executable reuses.
