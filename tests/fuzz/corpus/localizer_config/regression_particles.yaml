filter: {particles_max: 100000000}
