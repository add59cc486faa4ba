name: t
vehicel: {mass: 80}
