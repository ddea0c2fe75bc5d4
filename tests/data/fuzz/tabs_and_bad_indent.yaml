format: auvplan-scenario/1
world:
	bounds: {min: [0, 0, 0]}
  vehicles:
 - a
