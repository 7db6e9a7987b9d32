// Tetrahedral mesh of the box [0,1] x [0,0.5] x [0,0.5], parameterised by the
// element size h (set by particles_from_mesh through MeshParticleOptions::
// mesh_size), for tests/efg/mesh_particles.cc.
// Physical volume 2; physical surfaces 7 (x = 0) and 8 (x = 1).
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.25, Min 0.01, Max 1, Name "Parameters/h"} ];
Box(1) = {0, 0, 0, 1, 0.5, 0.5};
MeshSize{ PointsOf{ Volume{1}; } } = h;
eps = 1e-6;
Physical Volume(2) = {1};
Physical Surface(7) = Surface In BoundingBox{-eps, -eps, -eps, eps, 0.5 + eps, 0.5 + eps};
Physical Surface(8) = Surface In BoundingBox{1 - eps, -eps, -eps, 1 + eps, 0.5 + eps, 0.5 + eps};
