? [a, b]
: c
format: auvplan-scenario/1
