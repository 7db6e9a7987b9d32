// A rectangular plate with an edge notch, in quadrilaterals only: the 2D
// damage scene of issue 13 (parameter_files/notched-plate-damage-coupled.prm).
// SI units (m).
//
// The plate occupies 0 <= x <= L, 0 <= y <= B. The notch is a slot cut into
// the edge y = 0 at mid-length, a deep, of width w centred at x = L/2 (it
// occupies L/2 - w/2 < x < L/2 + w/2, 0 <= y < a), 10 mm by default. A
// slot one cell wide would not do for particles: the MLS supports of the
// particles on its two flanks (1.6 spacings) reach across it, so the
// particles see the slot's opening as a strain and the flanks damage (a
// scratch run at w = h = 5 mm dissipated 30 % more as efg than as fe, a
// quarter of it below the notch's tip). w must exceed a support radius
// less half a spacing at the coarsest h used.
//
// Five transfinite blocks: left and right of the notch below y = a, and
// left, above and right of it above y = a. h is the ONELAB parameter
// "Parameters/h" (Spall: Geometry/Mesh/Mesh size); each block edge of
// length l has Ceil(l / h) cells, so cells are at most h (the notch's
// column is exactly w wide, Ceil(w / h) cells). L, B, a and w are ONELAB parameters too
// (Geometry/Mesh/Parameters = L=0.3, a=0.03).
//
// Boundary ids (physical curves):
//   1 "x-" (x = 0), 2 "x+" (x = L), 3 "y-" (y = 0, both sides of the notch),
//   4 "y+" (y = B), 5 "notch" (its two flanks and its tip)
// Material: surface 1 "concrete".
DefineConstant[ h = {0.005, Min 0.0002, Max 0.05, Name "Parameters/h"} ];
DefineConstant[ L = {0.2, Min 0.01, Max 10, Name "Parameters/L"} ];
DefineConstant[ B = {0.1, Min 0.01, Max 10, Name "Parameters/B"} ];
DefineConstant[ a = {0.02, Min 0.001, Max 10, Name "Parameters/a"} ];
DefineConstant[ w = {0.01, Min 0.0001, Max 1, Name "Parameters/w"} ];
If (a >= B || w >= L / 2)
  Error("Parameters/a: the notch (a = %g, w = %g) must leave a ligament (B = %g, L = %g)", a, w, B, L);
  Abort;
EndIf

x1 = L / 2 - w / 2;
x2 = L / 2 + w / 2;
// The 1e-6 keeps a length that is a whole number of h at that number.
n_s = Ceil(x1 / h - 1e-6);       // each side of the notch, along x
n_w = Ceil(w / h - 1e-6);        // across the notch
n_a = Ceil(a / h - 1e-6);        // along the notch's depth
n_b = Ceil((B - a) / h - 1e-6);  // the ligament

Point(1) = {0, 0, 0};
Point(2) = {x1, 0, 0};
Point(3) = {x2, 0, 0};
Point(4) = {L, 0, 0};
Point(5) = {0, a, 0};
Point(6) = {x1, a, 0};
Point(7) = {x2, a, 0};
Point(8) = {L, a, 0};
Point(9) = {0, B, 0};
Point(10) = {x1, B, 0};
Point(11) = {x2, B, 0};
Point(12) = {L, B, 0};

// Along x.
Line(1) = {1, 2};
Line(2) = {3, 4};
Line(3) = {5, 6};
Line(4) = {6, 7};
Line(5) = {7, 8};
Line(6) = {9, 10};
Line(7) = {10, 11};
Line(8) = {11, 12};
// Along y, below y = a.
Line(9) = {1, 5};
Line(10) = {2, 6};
Line(11) = {3, 7};
Line(12) = {4, 8};
// Along y, above y = a.
Line(13) = {5, 9};
Line(14) = {6, 10};
Line(15) = {7, 11};
Line(16) = {8, 12};

Curve Loop(1) = {1, 10, -3, -9};   // left of the notch
Curve Loop(2) = {2, 12, -5, -11};  // right of the notch
Curve Loop(3) = {3, 14, -6, -13};  // above y = a, left
Curve Loop(4) = {4, 15, -7, -14};  // above the notch
Curve Loop(5) = {5, 16, -8, -15};  // above y = a, right
For k In {1:5}
  Plane Surface(k) = {k};
EndFor
Transfinite Curve{1, 2, 3, 5, 6, 8} = n_s + 1;
Transfinite Curve{4, 7} = n_w + 1;
Transfinite Curve{9:12} = n_a + 1;
Transfinite Curve{13:16} = n_b + 1;
Transfinite Surface{1:5};
Recombine Surface{1:5};

Physical Surface("concrete", 1) = {1:5};
Physical Curve("x-", 1) = {9, 13};
Physical Curve("x+", 2) = {12, 16};
Physical Curve("y-", 3) = {1, 2};
Physical Curve("y+", 4) = {6, 7, 8};
Physical Curve("notch", 5) = {10, 4, 11};
