# Geometrically rich street, handheld walk (the built-in default of stlio-sim).
# Buildings, poles, trees and parked cars on both sides; pedestrians on the sidewalks and road,
# traffic in both directions. Try other sensors with: stlio-sim street_walk.yaml OUT --sensor os1-64
name: street_walk
description: Handheld walk along a busy street lined with buildings, 2 s stationary start.
seed: 7
duration: 60
sensor:
  model: vlp16
imu:
  rate: 200
trajectory:
  motion: walk
  speed: 1.4
  waypoints: [[0, -5], [38, -5], [38, 5], [0, 5]]
  loop: true
world:
  streets:
    - start: [-30, 0]
      length: 110
      half_width: 8
objects:
  walkers:
    - count: 14
      min: [-10, -10]
      max: [50, 10]
  lanes:
    - from: [-60, -2.5]
      to: [100, -2.5]
      count: 3
      speed_min: 6
      speed_max: 10
    - from: [100, 2.5]
      to: [-60, 2.5]
      count: 3
      speed_min: 6
      speed_max: 10
