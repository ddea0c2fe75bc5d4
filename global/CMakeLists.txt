# global library (see issues 3 and 4)
