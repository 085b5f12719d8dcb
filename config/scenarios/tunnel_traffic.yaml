# Geometrically degenerate: a long tunnel driven at vehicle speed, its walls bare but for small
# fixtures every 5 m (the only hold along the axis: condition numbers in the thousands), with a
# truck ahead keeping exactly the sensor's speed (it looks static to the sensor: the classic
# failure), cars overtaking in the middle lane, and oncoming traffic. Seen by a forward-looking
# Livox Avia, whose view the truck fills. A short street before the entrance lets the IMU settle.
name: tunnel_traffic
description: 60 s through a bare 900 m tunnel at 12 m/s with a truck holding station ahead.
seed: 23
duration: 60
sensor:
  model: avia
imu:
  rate: 200
trajectory:
  motion: vehicle
  speed: 12
  waypoints: [[-40, -3.5], [900, -3.5]]
  loop: false
world:
  streets:
    - start: [-80, 0]
      length: 75
      half_width: 7
      tree_spacing: 0
  tunnels:
    - start: [0, 0]
      length: 900
      width: 12
      height: 6
      feature_spacing: 5
objects:
  list:
    - kind: truck
      follow_sensor: {along: 14, lateral: 0}
    - kind: car
      follow_sensor: {along: -12, lateral: 0, wander: 1.5}
  lanes:
    - from: [-60, 0]
      to: [950, 0]
      count: 4
      speed_min: 15
      speed_max: 18
    - from: [950, 3.5]
      to: [-60, 3.5]
      count: 10
      speed_min: 10
      speed_max: 14
      truck_share: 0.3
