# The heed command line (filled in below).
