aliasing: {fraction: .nan}
