// The Hanchak et al. (1992) slab: 610 x 610 x 178 mm of concrete, struck at
// the centre of its front face. SI units (m). Hexahedra only.
//
// The slab occupies |x|, |y| <= W, 0 <= z <= T: the impact axis is the z
// axis and the projectile travels in +z into the front face z = 0.
//
// Grading (see meshes/README.md): a core |x|, |y| <= a around the axis has
// cells of size h in x and y; four blocks join it to the outer sides along
// rays from the core corners to the slab corners (an O-grid), with cells
// that grow by the factor qr per cell along the rays; through the
// thickness the layers grow by qz per layer from h at the front face. The
// mesh is hanchak-slab-quarter.geo at the same h mirrored at x = 0 and
// y = 0 (four times its cells).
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
//   surface 1 "front"    (z = 0, the impact face)
//   surface 2 "back"     (z = T)
//   surface 3 "lateral"  (|x| = W and |y| = W)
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

// Cell counts from h, as in hanchak-slab-quarter.geo (2 n_c across the core
// so that the mesh is symmetric about x = 0 and y = 0).
n_c = Ceil(a / h - 1e-6);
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

// Core corners 1-4 and slab corners 5-8, counter-clockwise from (-, -).
Point(1) = {-a, -a, 0};
Point(2) = {a, -a, 0};
Point(3) = {a, a, 0};
Point(4) = {-a, a, 0};
Point(5) = {-W, -W, 0};
Point(6) = {W, -W, 0};
Point(7) = {W, W, 0};
Point(8) = {-W, W, 0};

Line(1) = {1, 2};  // core sides
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {5, 6};  // slab sides
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 5};
Line(9) = {1, 5};  // rays from the core corners to the slab corners
Line(10) = {2, 6};
Line(11) = {3, 7};
Line(12) = {4, 8};

Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};            // core
Curve Loop(2) = {-1, 9, 5, -10};
Plane Surface(2) = {2};            // block toward y = -W
Curve Loop(3) = {-2, 10, 6, -11};
Plane Surface(3) = {3};            // block toward x = W
Curve Loop(4) = {-3, 11, 7, -12};
Plane Surface(4) = {4};            // block toward y = W
Curve Loop(5) = {-4, 12, 8, -9};
Plane Surface(5) = {5};            // block toward x = -W

Transfinite Curve{1 : 8} = 2 * n_c + 1;
Transfinite Curve{9 : 12} = n_r + 1 Using Progression qr;
Transfinite Surface{1 : 5};
Recombine Surface{1 : 5};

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
Extrude {0, 0, T} { Surface{1 : 5}; Layers{layer_cells[], layer_heights[]}; Recombine; }

e = 1e-6;
Physical Volume("concrete", 1) = Volume{:};
Physical Surface("front", 1) = Surface In BoundingBox{-W - e, -W - e, -e, W + e, W + e, e};
Physical Surface("back", 2) = Surface In BoundingBox{-W - e, -W - e, T - e, W + e, W + e, T + e};
Physical Surface("lateral", 3) = {Surface In BoundingBox{W - e, -W - e, -e, W + e, W + e, T + e},
                                  Surface In BoundingBox{-W - e, -W - e, -e, -W + e, W + e, T + e},
                                  Surface In BoundingBox{-W - e, W - e, -e, W + e, W + e, T + e},
                                  Surface In BoundingBox{-W - e, -W - e, -e, W + e, -W + e, T + e}};
