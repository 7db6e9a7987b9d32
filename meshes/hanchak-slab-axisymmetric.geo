// The Hanchak et al. (1992) slab as an axisymmetric model: the meridian
// section (r, z) in [0, R] x [0, T], x = r and y = z, axis at r = 0. SI
// units (m). Quadrilaterals only.
//
// The slab is 610 x 610 x 178 mm; a disk stands in for the square. R is the
// radius of the inscribed circle, 305 mm (the half side), not the radius of
// the disk of equal area (0.61 / Sqrt(Pi) = 344 mm): so every point of the
// model is a point of the slab, the first wave reflected from the sides
// returns at the same time as from the nearest sides of the real slab, and
// the section is the plane y = 0 of the 3D meshes (hanchak-slab-3d.geo,
// hanchak-slab-quarter.geo) node for node. The equal-area disk would keep
// the mass instead; set R = 0.3442 (0.61 / Sqrt(Pi)) for it.
//
// The projectile travels along the axis in +z into the front face z = 0.
// Grading as in hanchak-slab-quarter.geo: cells of size h in r within the
// core r <= a, growing by qr per cell beyond it, and layers growing by qz
// per layer from h at the front face.
//
// h, R, T, a, qr and qz are the ONELAB parameters "Parameters/h",
// "Parameters/R", ..., "Parameters/qz", with the Hanchak slab as defaults. Spall sets h from its
// mesh size (Geometry/Mesh/Mesh size) and the others from
// Geometry/Mesh/Parameters (e.g. "T=0.3, qz=1"); gmsh -setnumber h 0.005
// -setnumber T 0.3 sets them on the command line. qr = qz = 1 gives uniform
// cells.
//
// Physical groups (ids are Spall's material and boundary ids):
//   surface 1 "concrete"
//   curve   1 "front"    (z = 0, the impact face)
//   curve   2 "back"     (z = T)
//   curve   3 "lateral"  (r = R)
//   curve   4 "axis"     (r = 0)
DefineConstant[ h = {0.01, Min 0.001, Max 0.1, Name "Parameters/h"} ];
// radius: the inscribed circle of the 610 mm square
DefineConstant[ R = {0.305, Name "Parameters/R"} ];
// thickness
DefineConstant[ T = {0.178, Name "Parameters/T"} ];
// radius of the uniform core (about 6 projectile diameters)
DefineConstant[ a = {0.075, Name "Parameters/a"} ];
// growth factor of the cells in r beyond the core (1: uniform)
DefineConstant[ qr = {1.12, Name "Parameters/qr"} ];
// growth factor of the layers through the thickness (1: uniform)
DefineConstant[ qz = {1.08, Name "Parameters/qz"} ];

// Refuse values that make no mesh (gmsh stops with the message).
If (!(T > 0))
  Error("Parameters/T: the thickness T must be > 0 m, got %g", T);
EndIf
If (!(a > 0) || !(a < R))
  Error("Parameters/a: the core radius a must lie in (0, R) = (0, %g) m, got %g",
        R, a);
EndIf
If (!(qr >= 1) || !(qz >= 1))
  Error("Parameters/qr, qz: the growth factors must be >= 1, got qr = %g, qz = %g",
        qr, qz);
EndIf

// Cell counts from h, as in hanchak-slab-quarter.geo.
n_c = Ceil(a / h - 1e-6);
// A factor of 1 (uniform cells) is the limit L / h of the series.
If (qr == 1)
  n_r = Max(1, Ceil((R - a) / h - 1e-6));
Else
  n_r = Max(1, Ceil(Log(1 + (R - a) * (qr - 1) / h) / Log(qr) - 1e-6));
EndIf
If (qz == 1)
  n_z = Max(1, Ceil(T / h - 1e-6));
Else
  n_z = Max(1, Ceil(Log(1 + T * (qz - 1) / h) / Log(qz) - 1e-6));
EndIf

Point(1) = {0, 0, 0};
Point(2) = {a, 0, 0};
Point(3) = {R, 0, 0};
Point(4) = {0, T, 0};
Point(5) = {a, T, 0};
Point(6) = {R, T, 0};

Line(1) = {1, 2};  // front, core
Line(2) = {2, 3};  // front, outside the core
Line(3) = {4, 5};  // back, core
Line(4) = {5, 6};  // back, outside the core
Line(5) = {1, 4};  // axis
Line(6) = {2, 5};  // r = a
Line(7) = {3, 6};  // lateral

Curve Loop(1) = {1, 6, -3, -5};
Plane Surface(1) = {1};  // core
Curve Loop(2) = {2, 7, -4, -6};
Plane Surface(2) = {2};  // outside the core

Transfinite Curve{1, 3} = n_c + 1;
Transfinite Curve{2, 4} = n_r + 1 Using Progression qr;
Transfinite Curve{5, 6, 7} = n_z + 1 Using Progression qz;
Transfinite Surface{1, 2};
Recombine Surface{1, 2};

Physical Surface("concrete", 1) = {1, 2};
Physical Curve("front", 1) = {1, 2};
Physical Curve("back", 2) = {3, 4};
Physical Curve("lateral", 3) = {7};
Physical Curve("axis", 4) = {5};
