# The generalization suite's objects (problems/generalization/pipeline.yaml): none of them is
# one of the paper's five, none was seen when the classifier or the paper's databases were made.
# - procedural objects (geometry/families.hpp) at seed 7, generated when loaded: the shipped
#   classifier's dataset (problems/stability/dataset.yaml, models/stability) used seed 1,
#   objects 0-17 of every family;
# - the shipped catalog's mug, wine glass, cylinder and sphere (models/objects, included);
# - scanned-looking shapes from CGAL's sample data (Debian package libcgal-demo,
#   /usr/share/doc/libcgal-dev/data.tar.gz, data/meshes/), files unchanged in meshes/,
#   scaled here to a graspable size.
include: [../../models/objects/objects.yaml]
objects:
  - {name: bottle_s7, family: bottle, seed: 7, index: 0}
  - {name: can_s7, family: can, seed: 7, index: 0}
  - {name: jar_s7, family: jar, seed: 7, index: 0}
  - {name: ellipsoid_s7, family: ellipsoid, seed: 7, index: 0}
  - {name: flask_s7, family: flask, seed: 7, index: 0}
  - {name: jug_s7, family: jug, seed: 7, index: 0}
  - {name: prism_s7, family: prism, seed: 7, index: 0}
  - name: helmet
    file: meshes/helmet.off
    scale_to: 0.12
    mass_kg: 0.30
    material: plastic
    description: "helmet, closed coarse mesh (CGAL data/meshes/helmet.off), 120 mm"
  - name: elephant
    file: meshes/elephant.off
    scale_to: 0.15
    mass_kg: 0.30
    material: plastic
    description: "elephant figurine, scan (CGAL data/meshes/elephant.off), 150 mm long"
  - name: blob
    file: meshes/blob-closed.off
    scale_to: 0.10
    mass_kg: 0.30
    material: stone
    description: "smooth closed blob (CGAL data/meshes/blob-closed.off), 100 mm"
