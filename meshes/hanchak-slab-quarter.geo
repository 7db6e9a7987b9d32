// Quarter of the Hanchak et al. (1992) slab: 610 x 610 x 178 mm of concrete,
// struck at the centre of its front face. SI units (m). Hexahedra only.
//
// The slab occupies |x|, |y| <= W, 0 <= z <= T; this file meshes x, y >= 0
// with symmetry planes x = 0 and y = 0, so the impact axis is the z axis
// and the projectile travels in +z into the front face z = 0.
//
// Grading (see meshes/README.md): a core 0 <= x, y <= a around the axis has
// cells of size h in x and y; outside it, rays from the core to the outer
// sides carry cells that grow by the factor qr per cell; through the
// thickness the layers grow by qz per layer from h at the front face. The
// mesh is the quarter x, y >= 0 of hanchak-slab-3d.geo at the same h, and
// its face y = 0 is the mesh of hanchak-slab-axisymmetric.geo.
//
// h, R (= W, named as the radius of the axisymmetric file), T, a, qr and
// qz are the ONELAB parameters "Parameters/h", "Parameters/R", ...,
// "Parameters/qz", with the Hanchak slab as defaults. Spall sets h from its
// mesh size (Geometry/Mesh/Mesh size) and the others from
// Geometry/Mesh/Parameters (e.g. "T=0.3, qz=1"); gmsh -setnumber h 0.005
// -setnumber T 0.3 sets them on the command line. qr = qz = 1 gives uniform
// cells.
//
// Physical groups (ids are Spall's material and boundary ids):
//   volume  1 "concrete"
//   surface 1 "front"        (z = 0, the impact face)
//   surface 2 "back"         (z = T)
//   surface 3 "lateral"      (x = W and y = W)
//   surface 4 "symmetry x=0"
//   surface 5 "symmetry y=0"
DefineConstant[ h = {0.01, Min 0.001, Max 0.1, Name "Parameters/h"} ];
// half of the 610 mm side (named R as the axisymmetric radius)
DefineConstant[ R = {0.305, Name "Parameters/R"} ];
W = R;
// thickness
DefineConstant[ T = {0.178, Name "Parameters/T"} ];
// half width of the uniform core (about 6 projectile diameters)
DefineConstant[ a = {0.075, Name "Parameters/a"} ];
// growth factor of the cells along the rays (1: uniform)
DefineConstant[ qr = {1.12, Name "Parameters/qr"} ];
// growth factor of the layers through the thickness (1: uniform)
DefineConstant[ qz = {1.08, Name "Parameters/qz"} ];

// Refuse values that make no mesh (gmsh stops with the message).
If (!(T > 0))
  Error("Parameters/T: the thickness T must be > 0 m, got %g", T);
EndIf
If (!(a > 0) || !(a < W))
  Error("Parameters/a: the core half width a must lie in (0, R) = (0, %g) m, got %g",
        W, a);
EndIf
If (!(qr >= 1) || !(qz >= 1))
  Error("Parameters/qr, qz: the growth factors must be >= 1, got qr = %g, qz = %g",
        qr, qz);
EndIf

// Cell counts from h. The 1e-6 keeps a length that is a whole number of h
// (up to round-off) at that number, instead of one more.
n_c = Ceil(a / h - 1e-6);
// A geometric series whose first cell is at most h: h (q^n - 1) / (q - 1) >= L.
// A factor of 1 (uniform cells) is the limit L / h of the series.
If (qr == 1)
  n_r = Max(1, Ceil((W - a) / h - 1e-6));
Else
  n_r = Max(1, Ceil(Log(1 + (W - a) * (qr - 1) / h) / Log(qr) - 1e-6));
EndIf
If (qz == 1)
  n_z = Max(1, Ceil(T / h - 1e-6));
Else
  n_z = Max(1, Ceil(Log(1 + T * (qz - 1) / h) / Log(qz) - 1e-6));
EndIf

Point(1) = {0, 0, 0};
Point(2) = {a, 0, 0};
Point(3) = {a, a, 0};
Point(4) = {0, a, 0};
Point(5) = {W, 0, 0};
Point(6) = {W, W, 0};
Point(7) = {0, W, 0};

Line(1) = {1, 2};  // core, on y = 0
Line(2) = {2, 3};  // core, x = a
Line(3) = {4, 3};  // core, y = a
Line(4) = {1, 4};  // core, on x = 0
Line(5) = {2, 5};  // ray along y = 0
Line(6) = {3, 6};  // ray along the diagonal
Line(7) = {4, 7};  // ray along x = 0
Line(8) = {5, 6};  // outer side x = W
Line(9) = {7, 6};  // outer side y = W

Curve Loop(1) = {1, 2, -3, -4};
Plane Surface(1) = {1};          // core
Curve Loop(2) = {5, 8, -6, -2};
Plane Surface(2) = {2};          // block toward x = W
Curve Loop(3) = {3, 6, -9, -7};
Plane Surface(3) = {3};          // block toward y = W

Transfinite Curve{1, 2, 3, 4, 8, 9} = n_c + 1;
Transfinite Curve{5, 6, 7} = n_r + 1 Using Progression qr;
Transfinite Surface{1, 2, 3};
Recombine Surface{1, 2, 3};

// Layers whose thickness grows by qz from the front face: cumulative
// heights (qz^k - 1) / (qz^n_z - 1), k / n_z for qz = 1.
For k In {1 : n_z}
  layer_cells[k - 1] = 1;
  If (qz == 1)
    layer_heights[k - 1] = k / n_z;
  Else
    layer_heights[k - 1] = (qz^k - 1) / (qz^n_z - 1);
  EndIf
EndFor
Extrude {0, 0, T} { Surface{1, 2, 3}; Layers{layer_cells[], layer_heights[]}; Recombine; }

e = 1e-6;
Physical Volume("concrete", 1) = Volume{:};
Physical Surface("front", 1) = Surface In BoundingBox{-e, -e, -e, W + e, W + e, e};
Physical Surface("back", 2) = Surface In BoundingBox{-e, -e, T - e, W + e, W + e, T + e};
Physical Surface("lateral", 3) = {Surface In BoundingBox{W - e, -e, -e, W + e, W + e, T + e},
                                  Surface In BoundingBox{-e, W - e, -e, W + e, W + e, T + e}};
Physical Surface("symmetry x=0", 4) = Surface In BoundingBox{-e, -e, -e, e, W + e, T + e};
Physical Surface("symmetry y=0", 5) = Surface In BoundingBox{-e, -e, -e, W + e, e, T + e};
