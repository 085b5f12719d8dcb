# Vehicle sequence: a long street with side streets at 10 m/s, traffic in both directions.
name: vehicle_street
description: Car-mounted sensor driving 600 m down a long street with traffic.
seed: 11
duration: 60
sensor:
  model: os1-64
imu:
  rate: 200
trajectory:
  motion: vehicle
  speed: 10
  waypoints: [[0, -2.5], [700, -2.5]]
  loop: false
world:
  streets:
    - start: [-40, 0]
      length: 800
      half_width: 7
      cross_street_every: 90
objects:
  walkers:
    - count: 20
      min: [0, -10]
      max: [650, 10]
  lanes:
    - from: [-100, -2.5]
      to: [800, -2.5]
      count: 6
      speed_min: 8
      speed_max: 13
    - from: [800, 2.5]
      to: [-100, 2.5]
      count: 8
      speed_min: 8
      speed_max: 13
