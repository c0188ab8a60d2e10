frontend: {type: lidar}
hypotheses: {fraction: .nan}
