format: auvplan-scenario/1
name: a
---
format: auvplan-scenario/1
name: b
