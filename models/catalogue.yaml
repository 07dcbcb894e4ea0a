# models/catalogue.yaml — the objects the bench can place (regenerate meshes: see models/README.md)
objects:
  yellow_cup:
    mesh: yellow_cup/yellow_cup.obj   # relative to this file
    role: target                      # target | occluder
    mass_kg: 0.15
    friction: 0.8
    collision: convex_hull
    found_on: [table]                 # contexts the object is found on
    description: "yellow cup, 8.5 cm top diameter, 6 cm bottom diameter, 9.5 cm high"
  red_can:
    mesh: red_can/red_can.obj
    role: target
    mass_kg: 0.35
    friction: 0.6
    collision: convex_hull
    found_on: [table]
    description: "red drinks can, 6.6 cm diameter, 12.2 cm high"
  green_bottle:
    mesh: green_bottle/green_bottle.obj
    role: target
    mass_kg: 0.4
    friction: 0.6
    collision: convex_hull
    found_on: [table]
    description: "small green bottle, 6.5 cm body diameter, 2.5 cm neck, 19 cm high"
  blue_box:
    mesh: blue_box/blue_box.obj
    role: target
    mass_kg: 0.25
    friction: 0.8
    collision: convex_hull
    found_on: [table]
    description: "blue box, 10 x 6 cm, 14 cm high"
  white_bowl:
    mesh: white_bowl/white_bowl.obj
    role: target
    mass_kg: 0.3
    friction: 0.7
    collision: convex_hull
    found_on: [table]
    description: "cream bowl with a blue pattern, 15 cm diameter, 6 cm high"
  orange_jar:
    mesh: orange_jar/orange_jar.obj
    role: target
    mass_kg: 0.4
    friction: 0.7
    collision: convex_hull
    found_on: [table]
    description: "orange jar with a lid, 9 cm diameter, 8 cm high"
  purple_prism:
    mesh: purple_prism/purple_prism.obj
    role: target
    mass_kg: 0.2
    friction: 0.8
    collision: convex_hull
    found_on: [table]
    description: "purple hexagonal prism, 7 cm across corners, 11 cm high"
  cereal_box_a:
    mesh: cereal_box_a/cereal_box_a.obj
    role: occluder
    mass_kg: 0.5
    friction: 0.8
    collision: convex_hull
    found_on: [table]
    description: "red cereal box with yellow print, 19 x 7 cm, 28 cm high"
  cereal_box_b:
    mesh: cereal_box_b/cereal_box_b.obj
    role: occluder
    mass_kg: 0.7
    friction: 0.8
    collision: convex_hull
    found_on: [table]
    description: "green cereal box with white print, 24 x 8 cm, 32 cm high"
  tall_bottle_a:
    mesh: tall_bottle_a/tall_bottle_a.obj
    role: occluder
    mass_kg: 0.9
    friction: 0.5
    collision: convex_hull
    found_on: [table]
    description: "brown glass bottle with a cream label, 9 cm diameter, 30 cm high"
  tall_bottle_b:
    mesh: tall_bottle_b/tall_bottle_b.obj
    role: occluder
    mass_kg: 0.8
    friction: 0.6
    collision: convex_hull
    found_on: [table]
    description: "light blue water bottle, 7.5 cm diameter, 28 cm high"
