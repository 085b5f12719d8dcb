# Dynamic-object dominated: a crowd surrounds the sensor and walks with it across an open square
# whose only static structure is the ground, a few poles and low blocks. Seen by a handheld
# Livox Mid-360, in which the crowd fills most of the picture. (With the Avia's 70 deg view the
# poles are mostly hidden and the square leaves x, y and yaw to the IMU: no estimator holds it.)
name: crowd
description: Handheld walk inside a crowd of 28 people moving with the sensor, sparse statics.
seed: 31
duration: 60
sensor:
  model: mid360
imu:
  rate: 200
trajectory:
  motion: walk
  speed: 1.2
  waypoints: [[0, 0], [30, 0], [30, 20], [0, 20]]
  loop: true
world:
  scatter:
    - min: [-40, -30]
      max: [70, 50]
      poles: 14
      boxes: 5
      keep_clear_min: [-8, -8]
      keep_clear_max: [38, 28]
objects:
  crowds:
    - count: 28
      radius_min: 1.2
      radius_max: 8
      wander: 0.5
  walkers:
    - count: 12
      min: [-10, -10]
      max: [40, 30]
