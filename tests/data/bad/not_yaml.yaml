time: {dt: 0.01, duration: 5
robots: [
