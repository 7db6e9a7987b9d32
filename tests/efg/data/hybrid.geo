// A conforming mesh with all four kinds of linear 3D cells, for
// tests/efg/mesh_particles.cc: hexahedra in [0,1]^3 (transfinite),
// tetrahedra in [1,2] x [0,1]^2, pyramids where the tetrahedra meet the
// hexahedra's quadrilateral faces, and above both (z in [1,1.5]) an
// extruded layer: hexahedra over the quadrilaterals, prisms over the
// triangles. Volume 3 in all. No physical groups.
//   gmsh -3 -format msh41 hybrid.geo -o hybrid.msh
// The test reads the .msh: gmsh 4.8.4 aborts when it meshes pyramids again
// after a gmsh::finalize() (which deal.II's GridIn::read_msh calls).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
BooleanFragments{ Volume{1, 2}; Delete; }{}
eps = 1e-6;
hex_curves[] = Curve In BoundingBox{-eps, -eps, -eps, 1 + eps, 1 + eps, 1 + eps};
hex_surfaces[] = Surface In BoundingBox{-eps, -eps, -eps, 1 + eps, 1 + eps, 1 + eps};
Transfinite Curve{hex_curves[]} = 3;
Transfinite Surface{hex_surfaces[]};
Recombine Surface{hex_surfaces[]};
Transfinite Volume{1};
top[] = Surface In BoundingBox{-eps, -eps, 1 - eps, 2 + eps, 1 + eps, 1 + eps};
Extrude {0, 0, 0.5} { Surface{top[]}; Layers{2}; Recombine; }
MeshSize{ PointsOf{ Volume{2}; } } = 0.5;
