vehicle:
	mass: 80
