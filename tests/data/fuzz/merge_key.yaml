base: &b {radius: 0.5}
format: auvplan-scenario/1
name: m
vehicle: {<<: *b, speed: 1}
