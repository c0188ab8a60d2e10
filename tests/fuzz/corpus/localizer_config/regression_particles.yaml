frontend: {type: lidar}
filter: {particles: 100000000}
