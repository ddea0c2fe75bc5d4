format: auvplan-scenario/1
name: utf
description: "ÿþÃ( â‚"
world: {bounds: {min: [0, 0, 0], max: [10, 10, 10]}}
vehicles: [{name: a, start: [1, 1, 1], goals: [[2, 2, 2]]}]
