// Triangle mesh of the square [0,1]^2 whose curve loop runs clockwise, so
// that gmsh orients every triangle negatively; for tests/efg/mesh_particles.cc.
// No mesh size parameter: MeshParticleOptions::mesh_size acts through
// Mesh.MeshSizeMax. Physical curve 4 (y = 0); no physical surface.
Point(1) = {0, 0, 0, 1};
Point(2) = {0, 1, 0, 1};
Point(3) = {1, 1, 0, 1};
Point(4) = {1, 0, 0, 1};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Curve(4) = {4};
