# Object catalogue of `dynamics_client dataset` (ObjectCatalogue, proto/bathyray/v1/dataset.proto).
# Mesh files are relative to this file; their frame O is described in README.md here.
# Class order gives the 1-based category ids of the labels (mine_cylinder = 1, ...).
objects:
  - class_name: mine_cylinder
    mesh: mine_cylinder.off
    scale: {min: 0.9, max: 1.1}
    materials: [steel, aluminium]
    max_tilt_deg: 0
    buriable: true
    description: "Cylindrical ground mine, 0.53 m x 2.0 m, lying on its side"
  - class_name: mine_sphere
    mesh: mine_sphere.off
    scale: {min: 0.8, max: 1.2}
    materials: [steel]
    max_tilt_deg: 0
    buriable: true
    description: "Spherical mine, diameter 1.0 m"
  - class_name: manta_mine
    mesh: manta_mine.off
    scale: {min: 0.95, max: 1.05}
    materials: [plastic, steel]
    max_tilt_deg: 0
    buriable: true
    description: "Manta-type ground mine, truncated cone 0.98 m base, 0.48 m high"
  - class_name: tyre
    mesh: tyre.off
    scale: {min: 0.8, max: 1.3}
    materials: [rubber]
    max_tilt_deg: 10
    buriable: true
    description: "Car tyre lying flat, 0.65 m outer diameter"
  - class_name: pipe
    mesh: pipe.off
    scale: {min: 0.8, max: 1.2}
    materials: [steel, concrete]
    max_tilt_deg: 0
    buriable: true
    description: "Pipeline section, 0.5 m x 12 m, lying"
  - class_name: cable
    mesh: cable.off
    scale: {min: 0.9, max: 1.1}
    materials: [plastic, rubber]
    max_tilt_deg: 0
    buriable: true
    description: "Seabed cable, 0.08 m x 20 m, gently sinuous"
  - class_name: box
    mesh: box.off
    scale: {min: 0.7, max: 1.5}
    materials: [wood, steel, plastic]
    max_tilt_deg: 15
    buriable: false
    description: "Crate or container, 1.2 m x 0.8 m x 0.8 m"
  - class_name: wreck
    mesh: wreck.off
    scale: {min: 0.7, max: 1.3}
    materials: [steel, wood]
    max_tilt_deg: 12
    buriable: true
    description: "Small ship wreck, about 20 m x 6 m x 4 m, closed deck and a deckhouse"
  - class_name: rock
    mesh: rock_1.off
    scale: {min: 0.6, max: 1.6}
    materials: [rock]
    max_tilt_deg: 40
    buriable: false
    description: "Irregular boulder, about 1.5 m across"
