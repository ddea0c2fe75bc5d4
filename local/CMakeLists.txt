# local library (see issues 3 and 4)
