pedestrians:
  - {name: pedestrian_0, speed: 0.7, radius: 0.3, height: 1.7, waypoints: [[-10, -2.273946247], [0.8035619382, -2.273946247]]}
  - {name: pedestrian_1, speed: 0.7, radius: 0.3, height: 1.7, waypoints: [[-4.485045811, -10], [-4.485045811, -4.473946247]]}
  - {name: pedestrian_2, speed: 0.7, radius: 0.3, height: 1.7, waypoints: [[-4.723328675, -0.07394624728], [-4.723328675, 10]]}
