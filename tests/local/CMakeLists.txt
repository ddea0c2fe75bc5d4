# tests for auvplan::local (issue 4)
