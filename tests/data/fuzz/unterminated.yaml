format: "auvplan-scenario/1
name: [a, {b: c
