# tests for auvplan::global (issue 3)
