# Command-line tests: the spall binary run on one scene (or option) each, in a
# fresh temporary working directory, by check_cli.sh. Bad scenes must exit
# with 1 (invalid input), name the file, line and entry in their message, say
# what is allowed, and write nothing; good ones must run and write their
# output. The regexes use '.' where the message has a ';' (a CMake list
# separator), and their square brackets must balance (an open '[' hides the
# list separators after it).
set(SPALL_CLI_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh)
set(SPALL ${CMAKE_CURRENT_SOURCE_DIR})
set(BIN $<TARGET_FILE:spall-bin>)

# spall_cli_test(<case> <check_cli.sh arguments>...): the test cli/<case>.
function(spall_cli_test name)
  add_test(NAME cli/${name} COMMAND bash ${SPALL_CLI_CHECK} ${ARGN})
  set_tests_properties(cli/${name} PROPERTIES LABELS cli TIMEOUT 60)
endfunction()

# spall_bad_scene(<case> <line> <entry> <allowed> [--validate]): the scene
# bad/<case>.prm fails with "spall: error: <case>.prm:<line>: <entry>..."
# and a message matching <allowed>, and writes no <case>-output (nor
# anything else). <entry> and <allowed> are extended regexes.
function(spall_bad_scene name line entry allowed)
  set(files --copy ${SPALL}/bad/${name}.prm)
  if(EXISTS ${SPALL}/bad/${name}.msh)
    list(APPEND files --copy ${SPALL}/bad/${name}.msh)
  endif()
  spall_cli_test(${name} ${files} --exit 1
    --stderr "^spall: error: ${name}\\.prm:${line}: "
    --stderr "${entry}"
    --stderr "${allowed}"
    --no-output ${name}-output
    -- ${BIN} ${ARGN} ${name}.prm)
endfunction()

# Materials per region (Material/Regions): the example scene names its two
# materials at start-up and in summary.json; a region's entry without the
# region is refused, saying what to add.
spall_cli_test(materials_per_region
  --copy ${CMAKE_SOURCE_DIR}/parameter_files/two-material-bar.prm
  --stdout [=[, material linear elastic. zone: linear elastic$]=]
  --file-matches two-material-bar/summary.json [=["materials": \{$]=]
  --file-matches two-material-bar/summary.json [=[^    "zone": \{$]=]
  --file-matches two-material-bar/summary.json [=["status": "completed"]=]
  -- ${BIN} --set "Time/End time=2e-5" two-material-bar.prm)
# A random field of a region's model: the zone's viscous damage takes its
# tensile strength per point, the body (linear elastic) has none.
spall_cli_test(random_field_of_a_region
  --copy ${CMAKE_SOURCE_DIR}/parameter_files/two-material-bar.prm
  --stdout [=[^  random field Material/Region zone/Viscous damage/Tensile strength: lognormal\(3530000, 0\.18\)]=]
  --stdout [=[, material linear elastic. zone: viscous damage$]=]
  --file-matches two-material-bar/summary.json [=["status": "completed"]=]
  --file-matches two-material-bar/particles-00000.vtu [=[Name="tensile strength"]=]
  --file-matches two-material-bar/particles-00000.vtu [=[Name="material"]=]
  -- ${BIN} --set "Time/End time=3e-5"
     --set "Material/Region zone/Model name=viscous damage"
     --set "Material/Region zone/Viscous damage/Preset=hanchak 48 MPa"
     --set "Effects/Damage=true"
     --set "Stochastic/Random fields=Material/Region zone/Viscous damage/Tensile strength: lognormal(3.53e6, 0.18), 0.05"
     --set "Stochastic/Field sample=0"
     two-material-bar.prm)
spall_cli_test(region_entry_without_region
  --copy ${CMAKE_SOURCE_DIR}/parameter_files/two-material-bar.prm
  --exit 1
  --stderr [=[Material/Region far field: a region's subsection exists only for a region that Material/Regions names \(now 'zone'\). add 'far field' to it]=]
  --no-output two-material-bar
  -- ${BIN} --set "Material/Region far field/Model name=linear elastic"
     two-material-bar.prm)

# Positive tests.
spall_cli_test(help
  --stdout [=[--validate]=] --stdout [=[--set "Sub/Entry=value"]=]
  --stdout [=[^  spall material-point \[--set "Sub/Entry=value"\] FILE\.prm$]=]
  --stdout [=[^  spall compare \[--set "Sub/Entry=value"\] \[--threads N\] SCENE\.prm$]=]
  --stdout [=[^  spall sweep \[--set "Sub/Entry=value"\] \[--threads N\] SCENE\.prm$]=]
  --stdout [=[^  spall ensemble \[--set "Sub/Entry=value"\] \[--threads N\] SCENE\.prm$]=]
  --stdout [=[^  spall study \[--set "Sub/Entry=value"\] \[--threads N\] SCENE\.prm$]=]
  -- ${BIN} --help)
spall_cli_test(print_parameters
  --stdout [=[^ *set Dilation += 1\.6$]=]
  --stdout [=[# Support radius of each particle as a multiple of its spacing]=]
  --stdout [=[Units: m\.]=]
  --stdout [=[^ *# Allowed: \[Double 0\.\.\.MAX_DOUBLE \(inclusive\)\]$]=]
  -- ${BIN} --print-parameters)
spall_cli_test(validate_good
  --copy ${SPALL}/good/small_box.prm
  --stdout [=[^small_box\.prm: valid$]=]
  --no-output small-box-output
  -- ${BIN} --validate small_box.prm)
spall_cli_test(run_good
  --copy ${SPALL}/good/small_box.prm
  --file-matches small-box-output/summary.json [=["status": "completed"]=]
  --file-matches small-box-output/summary.json [=["simulated_time": 1e-05,]=]
  --file-matches small-box-output/overrides.txt [=[^--set "Time/End time=1e-5"$]=]
  --same ${SPALL}/good/small_box.prm small-box-output/small_box.prm
  --file small-box-output/statistics.csv
  --file small-box-output/solution.pvd
  -- ${BIN} --set "Time/End time=1e-5" small_box.prm)

# The start-up banner lists the active effects: the tiny scene with the
# viscous damage model and Effects/Damage on (the cube moves rigidly, so
# nothing damages; the banner is what is checked), and the run's summary
# says the same; the statistics carry the model's dissipated energy.
spall_cli_test(banner_lists_damage
  --copy ${SPALL}/good/small_box.prm
  --stdout [=[^  Active effects: damage$]=]
  --stdout [=[, material viscous damage$]=]
  --file-matches small-box-output/summary.json [=["active_effects": \["damage"\]]=]
  --file-matches small-box-output/statistics.csv [=[,dissipated_energy \[J\]$]=]
  --file-matches small-box-output/summary.json [=["status": "completed"]=]
  -- ${BIN} --set "Time/End time=1e-5"
     --set "Material/Model name=viscous damage"
     --set "Material/Viscous damage/Preset=hanchak 48 MPa"
     --set "Effects/Damage=true" small_box.prm)

# Bad scenes, some checked by --validate and some by a plain run.
spall_bad_scene(unknown_entry 16
  [=[: Material/Linear elastic/Densty: ]=]
  [=[no entry 'Densty' in subsection 'Material/Linear elastic' \(did you mean 'Density'\?\). the entries there are: Density, Young's modulus]=]
  --validate)
spall_bad_scene(negative_density 16
  [=[: Material/Linear elastic/Density: ]=]
  [=[the value '-2440' is not allowed. allowed: \[Double 0\.\.\.MAX_DOUBLE \(inclusive\)\]$]=])
spall_bad_scene(missing_mesh 7
  [=[: Geometry/Mesh/File name: ]=]
  [=[cannot open the mesh file 'does-not-exist\.msh' \(looked beside the scene file and in the working directory\)]=])
spall_bad_scene(inverted_element 8
  [=[: Geometry/Mesh/File name: 'inverted_element\.msh': ]=]
  [=[element 2 \(hexahedron, centroid \(0\.015, 0\.005, 0\.005\)\) is inverted \(negative Jacobian determinant]=])
# The same mesh for the FE far field: the same reader refuses it, naming the
# element.
spall_cli_test(inverted_element_fe
  --copy ${SPALL}/bad/inverted_element.prm --copy ${SPALL}/bad/inverted_element.msh
  --exit 1
  --stderr [=[^spall: error: inverted_element\.prm:8: Geometry/Mesh/File name: ]=]
  --stderr [=[element 2 \(hexahedron, centroid \(0\.015, 0\.005, 0\.005\)\) is inverted]=]
  --no-output inverted_element-output
  -- ${BIN} --set Discretization=fe inverted_element.prm)
spall_bad_scene(dilation_too_small 15
  [=[: EFG/Dilation: ]=]
  [=[0\.6 is too small for the linear MLS basis.*Increase the dilation \(1\.5 to 2\.2 is usual\)]=]
  --validate)
spall_bad_scene(time_step_too_large 25
  [=[: Time/Time step: ]=]
  [=[the time step 0\.001 s is above the stable time step [0-9.]+e-06 s .*use at most [0-9.]+e-06 s]=])
spall_bad_scene(empty_region 9
  [=[: Geometry/Box/Upper corner: ]=]
  [=[the box is empty along y: the upper corner's y \(0\) must exceed the lower corner's \(0\)]=]
  --validate)
spall_bad_scene(nan_value 17
  [=[: Material/Linear elastic/Young's modulus: ]=]
  [=[the value 'nan' is not a finite number. allowed: \[Double 0\.\.\.MAX_DOUBLE \(inclusive\)\]$]=])
spall_bad_scene(nan_in_list 9
  [=[: Geometry/Box/Upper corner: ]=]
  [=[the value '0\.03, nan, 0\.03' is not a finite number. allowed: \[List of <\[Double -MAX_DOUBLE\.\.\.MAX_DOUBLE \(inclusive\)\]> of length 2\.\.\.3 \(inclusive\)\]$]=]
  --validate)
spall_bad_scene(malformed_line 6
  [=[in subsection 'Geometry']=]
  [=[cannot parse the line 'Particle spacing = 0\.01'.*: each line must be 'set Entry = value', 'subsection Name', 'end']=]
  --validate)
spall_bad_scene(missing_end 13
  [=[no subsection 'Material' in subsection 'Geometry']=]
  [=[is an 'end' missing above this line\?\). the subsections there are: Box, Cylinder, Mesh]=]
  --validate)
spall_bad_scene(extra_end 3
  [=['end' without a matching 'subsection']=]
  [=[each 'end' closes the subsection opened last]=])
spall_bad_scene(unclosed_subsection 26
  [=[subsection 'Output']=]
  [=[is opened here but never closed: an 'end' is missing]=]
  --validate)
spall_bad_scene(unknown_model 14
  [=[: Material/Model name: ]=]
  [=[the value 'linear elastik' is not allowed. allowed: \[Selection holmquist johnson cook\|linear elastic\|neo-Hookean\|viscous damage \]$]=])
spall_bad_scene(damage_unsupported 23
  [=[: Effects/Damage: ]=]
  [=[material model 'linear elastic' cannot simulate damage. models that can: ]=])
spall_bad_scene(unknown_boundary_id 23
  [=[: Boundary conditions/Fixed boundaries: ]=]
  [=[boundary id 7 does not occur in the geometry. its boundary ids are: 0, 1, 2, 3, 4, 5$]=])
spall_bad_scene(duplicate_boundary_id 24
  [=[: Boundary conditions/Velocity boundaries: ]=]
  [=[boundary id 1 is also listed in 'Fixed boundaries'. give each boundary one condition]=]
  --validate)
spall_bad_scene(bad_expression 26
  [=[: Boundary conditions/Prescribed velocity/Function expression: ]=]
  [=[Missing parenthesis in .* at position 26. expressions use muparser syntax]=])
# Issue 14: a pressure of x is refused, not evaluated at x = 0.
spall_bad_scene(pressure_of_x 28
  [=[: Boundary conditions/Pressure/Function expression: ]=]
  [=[in the names t,P,e,pi \(a function of time only: x, y and z are not available]=])

# Issue 14: a probe point outside the body is refused as such (the probe,
# its coordinates, the body's bounding box), not as a dilation too small
# for the MLS basis ...
spall_bad_scene(probe_outside 34
  [=[: Output/Probe points: ]=]
  [=[probe 0 at \(0\.05, 0\.015, 0\.015\) lies outside the body \(in no particle cell. the body's bounding box is \(0, 0, 0\) to \(0\.03, 0\.03, 0\.03\), and a hole in it is outside too\). give probe points inside the body or on its surface$]=]
  --validate)
# ... and so is one in a hole, where the particles' supports around it
# would have given it shape functions: the plate with a hole of the worked
# example (user guide §11), at its coarse size, with the probe on the
# hole's axis, for each discretisation (particle cells, FE cells, both).
set(SPALL_PLATE ${CMAKE_SOURCE_DIR}/parameter_files/plate-with-hole-coupled.prm)
set(SPALL_PLATE_COARSE --set "Geometry/Mesh/Mesh size=0.02")
foreach(discretization coupled efg fe)
  if(discretization STREQUAL "coupled")
    set(cells "FE or particle cell")
  elseif(discretization STREQUAL "efg")
    set(cells "particle cell")
  else()
    set(cells "FE cell")
  endif()
  spall_cli_test(probe_in_hole_${discretization}
    --exit 1
    --stderr [=[^spall: error: --set: Output/Probe points: probe 1 at \(0\.15, 0\.15, 0\.025\) lies outside the body \(in no ]=]
    --stderr "${cells}. the body's bounding box is \\(0, 0, 0\\) to \\(0\\.3, 0\\.3, 0\\.05\\), and a hole in it is outside too"
    --no-output plate-with-hole-coupled
    -- ${BIN} --validate ${SPALL_PLATE} ${SPALL_PLATE_COARSE}
       --set Discretization=${discretization}
       --set "Output/Probe points=0.15, 0.2005, 0.025$<SEMICOLON> 0.15, 0.15, 0.025")
endforeach()
# A mesh size far too coarse for the body (one layer of cells through the
# 5 cm plate) is refused as such, for the particles and for the FE mesh,
# with the size that would do.
foreach(discretization efg fe)
  spall_cli_test(mesh_size_too_coarse_${discretization}
    --exit 1
    --stderr [=[^spall: error: --set: Geometry/Mesh/Mesh size: the mesh of '.*plate-with-hole\.geo' \(Mesh size 0\.1 m\) has cells of about 0\.0599 m \(the median\), more than half of the body's smallest extent, 0\.05 m along z \(bounding box \(0, 0, 0\) to \(0\.3, 0\.3, 0\.05\)\): fewer than 2 cells across it, which no particle support or element resolves. use a mesh size of at most 0\.025 m]=]
    --no-output plate-with-hole-coupled
    -- ${BIN} --validate ${SPALL_PLATE} --set "Geometry/Mesh/Mesh size=0.1"
       --set Discretization=${discretization})
endforeach()

# Issue 14: --validate states the P-wave speed (sqrt((lambda + 2 mu) / rho)
# = 4031.98 m/s for E = 35.7 GPa, nu = 0.2, rho = 2440 kg/m^3), the stable
# and the chosen step, the steps to the end time and the load's duration
# in steps: the pulse of compare_bar.prm lasts T = 2.48e-5 s (to 1e-6 of
# its peak, so 3 digits), at 1.123e-6 s per step about 22 of them.
spall_cli_test(validate_banner
  --copy ${SPALL}/good/compare_bar.prm
  --stdout [=[^  P-wave speed 4031\.98 m/s. time step 1\.12[0-9]*e-06 s \(stable 1\.24[0-9]*e-06 s\), 98 steps to 0\.00011 s$]=]
  --stdout [=[^  load: prescribed velocity pulse of 2\.48e-05 s, 22\.1 steps per load duration$]=]
  --stdout [=[^compare_bar\.prm: valid$]=]
  --no-output compare-bar-output
  -- ${BIN} --validate compare_bar.prm)
spall_cli_test(validate_banner_no_load
  --copy ${SPALL}/good/small_box.prm
  --stdout [=[^  P-wave speed 4031\.98 m/s. time step 1\.939[0-9]*e-06 s \(stable 2\.154[0-9]*e-06 s\), 52 steps to 0\.0001 s$]=]
  --stdout [=[^  load: no prescribed load that varies in time$]=]
  --no-output small-box-output
  -- ${BIN} --validate small_box.prm)

# A load held on after its ramp: its rise time (the minimal scene's
# p min(t / T, 1) with T = 5e-5 s, to within 0.1 % of its peak: 4.995e-5
# s, 20.7 steps of 2.414e-6 s).
spall_cli_test(validate_banner_rise_time
  --copy ${SPALL}/good/minimal.prm
  --stdout [=[^  load: pressure rise time 4\.99e-05 s, 20\.7 steps per load duration$]=]
  --no-output minimal-output
  -- ${BIN} --validate minimal.prm)

# Implausible input runs with a warning naming the entry and the usual
# range, and Output/Strict = true makes it an error (exit 1, nothing
# written). A density of 2.4 kg/m^3 set in the file (so located at its
# line) ...
set(SPALL_DENSITY_WARNING [=[Material/Linear elastic/Density: 2\.4 kg/m\^3 is outside the usual range for concrete, 1500 to 3500 kg/m\^3]=])
spall_cli_test(implausible_density
  --copy ${SPALL}/bad/density_unit_slip.prm
  --stderr "^spall: warning: density_unit_slip\\.prm:19: ${SPALL_DENSITY_WARNING}$"
  --stdout [=[^density_unit_slip\.prm: valid$]=]
  --no-output density-unit-slip-output
  -- ${BIN} --validate density_unit_slip.prm)
spall_cli_test(implausible_density_strict
  --copy ${SPALL}/bad/density_unit_slip.prm --exit 1
  --stderr "^spall: error: density_unit_slip\\.prm:19: ${SPALL_DENSITY_WARNING} \\(an error because Output/Strict = true\\)$"
  --no-output density-unit-slip-output
  -- ${BIN} --set "Output/Strict=true" density_unit_slip.prm)
# ... and the run writes the warning into its summary.
spall_cli_test(implausible_density_summary
  --copy ${SPALL}/bad/density_unit_slip.prm
  --file-matches density-unit-slip-output/summary.json "\"warnings\": \\[\"${SPALL_DENSITY_WARNING}\"\\]"
  --file-matches density-unit-slip-output/summary.json [=["status": "completed"]=]
  -- ${BIN} --set "Time/End time=1e-6" density_unit_slip.prm)
# The modulus, Poisson's ratio, a strength and a step count of 1 (End time
# 1e-6 s at a stable step of about 2e-6 s), each set with --set on the
# tiny cube: a warning, and with Strict an error.
function(spall_implausible name entry message)
  spall_cli_test(implausible_${name}
    --copy ${SPALL}/good/small_box.prm
    --stderr "^spall: warning: --set: ${entry}: ${message}"
    --stdout [=[^small_box\.prm: valid$]=]
    --no-output small-box-output
    -- ${BIN} --validate ${ARGN} small_box.prm)
  spall_cli_test(implausible_${name}_strict
    --copy ${SPALL}/good/small_box.prm --exit 1
    --stderr "^spall: error: --set: ${entry}: ${message}.* \\(an error because Output/Strict = true\\)$"
    --no-output small-box-output
    -- ${BIN} --validate ${ARGN} --set "Output/Strict=true" small_box.prm)
endfunction()
spall_implausible(modulus [=[Material/Linear elastic/Young's modulus]=]
  [=[30 Pa is outside the usual range for concrete, 1e\+09 to 1e\+11 Pa]=]
  --set "Material/Linear elastic/Young's modulus=30")
spall_implausible(poissons_ratio [=[Material/Linear elastic/Poisson's ratio]=]
  [=[0\.45 is outside the usual range for concrete, 0\.05 to 0\.35]=]
  --set "Material/Linear elastic/Poisson's ratio=0.45")
spall_implausible(strength [=[Material/Holmquist johnson cook/fc]=]
  [=[4\.8e\+10 Pa is outside the usual range for concrete, 5e\+06 to 3e\+08 Pa]=]
  --set "Material/Model name=holmquist johnson cook"
  --set "Material/Holmquist johnson cook/fc=48e9")
spall_implausible(tensile_strength [=[Material/Holmquist johnson cook/T]=]
  [=[4e\+07 Pa is outside the usual range for concrete, 500000 to 2e\+07 Pa]=]
  --set "Material/Model name=holmquist johnson cook"
  --set "Material/Holmquist johnson cook/T=4e7")
spall_implausible(one_step [=[Time/End time]=]
  [=[the run reaches the end time 1e-06 s in 1 step of 1\.939[0-9]*e-06 s. the usual resolution is at least 10 steps to the end time \(hundreds or more\)\. The automatic step follows from the P-wave speed 4031\.98 m/s]=]
  --set "Time/End time=1e-6")
spall_implausible(short_load
  [=[Boundary conditions/Prescribed velocity/Function expression]=]
  [=[the prescribed velocity pulse of 5e-06 s is resolved by 2\.58 time steps of 1\.94e-06 s. the usual resolution is at least 10 steps per load duration]=]
  --set "Boundary conditions/Velocity boundaries=0"
  --set "Boundary conditions/Prescribed velocity/Function expression=if(t < 5e-6, 1, 0)$<SEMICOLON> 0$<SEMICOLON> 0")
# The screen's total wall time is the whole run's, the number of
# summary.json (to the 1 ms printed), and the step loop's is said apart.
spall_cli_test(total_wall_time
  --copy ${SPALL}/good/small_box.prm
  --stdout [=[^Step loop wall time 0:00:00 \([0-9.]+ s\)$]=]
  --stdout [=[^Total wall time [0-9.]+ s \(the whole run, as summary\.json's wall_time\), of which the step loop [0-9.]+ s$]=]
  -- bash -c [=["$0" --set "Output/Test mode=false" small_box.prm > screen.txt || exit
cat screen.txt
python3 - <<'END'
import json, re, sys
screen = open("screen.txt").read()
m = re.search(r"^Total wall time ([0-9.]+) s .* the step loop ([0-9.]+) s$", screen, re.M)
wall = json.load(open("small-box-output/summary.json"))["wall_time"]
if not m or abs(float(m.group(1)) - wall) > 5.1e-4 or not float(m.group(2)) <= float(m.group(1)):
    sys.exit("screen %s, summary.json wall_time %s" % (m and m.groups(), wall))
END]=] ${BIN})

# The energy balance error of the first levels of a pressure ramp (the
# user guide's minimal scene, a row per step): 0 at step 0, and 0 at step
# 1, where the ramp's first work is not booked yet (it read 1 before); from
# step 2 on a ratio of real energies (below 0.1 by then).
spall_cli_test(energy_error_first_rows
  --copy ${SPALL}/good/minimal.prm
  --file-matches minimal-output/statistics.csv [=[^0\.000000000e\+00,0,([^,]*,){6}0\.000000000e\+00,]=]
  --file-matches minimal-output/statistics.csv [=[^[^,]*,1,([^,]*,){6}0\.000000000e\+00,]=]
  --file-matches minimal-output/statistics.csv [=[^[^,]*,2,([^,]*,){6}[0-9]\.[0-9]{9}e-0[2-9],]=]
  -- ${BIN} --set "Time/End time=2e-5" minimal.prm)

# FE output (issue 14): the cells of a piece as one connected mesh (each
# vertex once: 81 x 7 vertices for the 80 x 6 cells of compare_bar.prm as
# fe, not 4 per cell), displacement and velocity as point data, the stress
# components, the pressure and the material state as cell data, one value
# per cell; the .pvtu record declares the same arrays.
spall_cli_test(fe_vtu_cell_data
  --copy ${SPALL}/good/compare_bar.prm
  -- bash -c [=["$0" --set Discretization=fe --set "Output/Write FE mesh=true" compare_bar.prm || exit
python3 - <<'END'
import base64, struct, sys
import xml.etree.ElementTree as ET
piece = ET.parse("compare-bar-output/fe-00000.000.vtu").find("UnstructuredGrid/Piece")
bad = []
if (piece.get("NumberOfPoints"), piece.get("NumberOfCells")) != ("567", "480"):
    bad.append("points, cells %s %s" % (piece.get("NumberOfPoints"), piece.get("NumberOfCells")))
def names(parent):
    return [a.get("Name") for a in parent] if parent is not None else []
cell = names(piece.find("CellData"))
if cell != ["stress_xx", "stress_yy", "stress_zz", "stress_xy", "stress_yz", "stress_xz", "pressure"]:
    bad.append("cell data %s" % cell)
if names(piece.find("PointData")) != ["displacement", "velocity"]:
    bad.append("point data %s" % names(piece.find("PointData")))
for array in piece.find("CellData"):
    raw = base64.b64decode(array.text.strip())
    if struct.unpack("<Q", raw[:8])[0] != 480 * 8 or len(raw) != 8 + 480 * 8:
        bad.append("%s: not 480 values" % array.get("Name"))
types = [a for a in piece.find("Cells") if a.get("Name") == "types"][0]
if set(base64.b64decode(types.text.strip())[8:]) != {9}:
    bad.append("cell types are not all VTK_QUAD")
record = ET.parse("compare-bar-output/fe-00000.pvtu").find("PUnstructuredGrid")
if names(record.find("PCellData")) != cell or names(record.find("PPointData")) != ["displacement", "velocity"]:
    bad.append("pvtu arrays")
if [p.get("Source") for p in record.findall("Piece")] != ["fe-00000.000.vtu"]:
    bad.append("pvtu pieces")
sys.exit(", ".join(bad) if bad else 0)
END]=] ${BIN})

# The worked hexahedral example of the user guide (§11), at its coarse
# size (2 cm cells, about 2 s): it runs, probe 0 at the hole reads the
# particles and probe 1 in the far field the FE mesh, the band takes less
# than half of the zone (no warning); a zone too small for its band warns
# naming Coupling/Overlap width and the share, and with Strict is refused.
spall_cli_test(plate_with_hole
  --file-matches plate-with-hole-coupled/summary.json [=["status": "completed"]=]
  --file-matches plate-with-hole-coupled/summary.json [=["probe_reads": \["particles", "FE"\]]=]
  --file-matches plate-with-hole-coupled/summary.json [=["warnings": \[\]]=]
  --file-matches plate-with-hole-coupled/summary.json [=["n_particles": 1020,]=]
  --file plate-with-hole-coupled/probes.csv
  -- ${BIN} ${SPALL_PLATE} ${SPALL_PLATE_COARSE} --set "Output/Test mode=true")
set(SPALL_PLATE_SMALL_ZONE --set "Coupling/Zone lower corner=0.09, 0.09, -1"
  --set "Coupling/Zone upper corner=0.21, 0.21, 1")
set(SPALL_BAND_WARNING [=[Coupling/Overlap width: the overlap band, 0\.02 m wide \(324 of the zone's 324 cells\), takes 100 % of the EFG zone's volume, where at most 50 % is usual: most of the zone is then covered twice]=])
spall_cli_test(plate_with_hole_small_zone
  --stderr "^spall: warning: .*plate-with-hole-coupled\\.prm:[0-9]+: ${SPALL_BAND_WARNING}"
  --stdout [=[plate-with-hole-coupled\.prm: valid$]=]
  --no-output plate-with-hole-coupled
  -- ${BIN} --validate ${SPALL_PLATE} ${SPALL_PLATE_COARSE} ${SPALL_PLATE_SMALL_ZONE})
spall_cli_test(plate_with_hole_small_zone_strict
  --exit 1
  --stderr "^spall: error: .*plate-with-hole-coupled\\.prm:[0-9]+: ${SPALL_BAND_WARNING}.*\\(an error because Output/Strict = true\\)$"
  --no-output plate-with-hole-coupled
  -- ${BIN} ${SPALL_PLATE} ${SPALL_PLATE_COARSE} ${SPALL_PLATE_SMALL_ZONE}
     --set "Output/Strict=true")

# Geometry/Mesh (issue 14's silent traps, and Geometry/Mesh/Parameters): a
# mesh file given with Region = box is refused, not ignored ...
spall_bad_scene(mesh_file_region_box 7
  [=[: Geometry/Mesh/File name: ]=]
  [=[a mesh file \('slab\.msh'\) is given while Geometry/Region = box, which does not use it. set Region = mesh to use the mesh, or leave the entry empty$]=]
  --validate)
# ... and a 2D scene with Region = mesh needs no Box entries (their defaults
# have three coordinates): valid.
spall_cli_test(mesh_2d_without_box
  --copy ${SPALL}/good/mesh_2d.prm --copy ${CMAKE_SOURCE_DIR}/meshes/bar-2d.geo
  --stdout [=[EFG: 160 particles, .*volume 0\.016 m\^3]=]
  --stdout [=[^mesh_2d\.prm: valid$]=]
  --no-output mesh-2d-output
  -- ${BIN} --validate mesh_2d.prm)
# Geometry/Mesh/Parameters: each error names the entry and its line; the
# scenes name the shipped axisymmetric slab, copied beside them.
function(spall_bad_mesh_parameters name allowed)
  spall_cli_test(${name} --copy ${SPALL}/bad/${name}.prm
    --copy ${CMAKE_SOURCE_DIR}/meshes/hanchak-slab-axisymmetric.geo
    --copy ${CMAKE_SOURCE_DIR}/tests/mesh/data/sheared_block_v4.msh
    --exit 1
    --stderr "^spall: error: ${name}\\.prm:[0-9]+: Geometry/Mesh/Parameters: "
    --stderr "${allowed}"
    --no-output ${name}-output
    -- ${BIN} --validate ${name}.prm)
endfunction()
spall_bad_mesh_parameters(mesh_parameters_unknown
  [=[:10: .*'t' is not a parameter of 'hanchak-slab-axisymmetric\.geo' \(no DefineConstant with Name "Parameters/t"\). the parameters it declares besides the mesh size h are: R, T, a, qr, qz$]=])
spall_bad_mesh_parameters(mesh_parameters_malformed
  [=[:10: .*'R' has no '='. expected 'name=value' pairs separated by commas, e\.g\. 'T=0\.3, R=0\.5']=])
spall_bad_mesh_parameters(mesh_parameters_h
  [=[:10: .*'h' is the mesh size: set it with Geometry/Mesh/Mesh size, not here$]=])
spall_bad_mesh_parameters(mesh_parameters_value
  [=[:10: .*Parameters/qr, qz: the growth factors must be >= 1, got qr = 1\.12, qz = 0\.5]=])
spall_bad_mesh_parameters(mesh_parameters_msh
  [=[:8: .*'sheared_block_v4\.msh' is a mesh, which has no parameters to set: Parameters apply to a \.geo file only. leave the entry empty$]=])
# The parameters reach the mesh: the axisymmetric slab at T = 0.3 m instead
# of 0.178 m has 0.3 / 0.178 times the volume (pi R^2 T = 0.0877 against
# 0.0520 m^3), and 30 instead of 18 uniform layers of 1 cm.
spall_cli_test(mesh_parameters_thickness_default
  --stdout [=[EFG: 558 particles, .*volume 0\.052 m\^3]=]
  -- ${BIN} --validate --set "Geometry/Mesh/Mesh size=0.01"
     ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-efg.prm)
spall_cli_test(mesh_parameters_thickness_0.3
  --stdout [=[EFG: 930 particles, .*volume 0\.0877 m\^3]=]
  -- ${BIN} --validate --set "Geometry/Mesh/Mesh size=0.01"
     --set "Geometry/Mesh/Parameters=qr=1, qz=1, T=0.3"
     ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-efg.prm)

# Every shipped Hanchak scene (48 and 140 MPa) is valid: the whole set-up,
# the stable step included, and it says what it holds. The axisymmetric
# ones as shipped (seconds); the 3D quarter ones at 1 cm (seconds; every
# entry but the size is theirs), and as shipped under the label "long"
# (about a minute each on the project's machine, more when it is loaded).
# The coarse far field of doc/performance.md (issue 10): the 3D quarter
# coupled scene on the 8 mm mesh with 2 particles per cell edge validates
# with its 14,536 particles of 4 mm and 8,096 FE cells (seconds).
spall_cli_test(validate_hanchak_3d_coarse_far_field
  --stdout [=[FE: 8096 Q1 cells, .* EFG: 14536 particles converted from the FE cells of the EFG zone \(8 per cell\)]=]
  --stdout [=[hanchak-48MPa-3d-quarter-coupled\.prm: valid$]=]
  -- ${BIN} --validate --set "FE/Integration=reduced"
     --set "Geometry/Mesh/Mesh size=0.008"
     --set "Coupling/Particles per cell edge=2"
     --set "Projectile/Striking velocity=749"
     ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-3d-quarter-coupled.prm)
# ... and the one 5.4 times cheaper than the seed-style scene: the 12 mm mesh,
# 3 particles per cell edge, the band at two particle support radii.
spall_cli_test(validate_hanchak_3d_coarse_far_field_k3
  --stdout [=[FE: 2655 Q1 cells, .* EFG: 15795 particles converted from the FE cells of the EFG zone \(27 per cell\)]=]
  --stdout [=[overlap band 0\.0128 m wide, 195 cells]=]
  --stdout [=[hanchak-48MPa-3d-quarter-coupled\.prm: valid$]=]
  -- ${BIN} --validate --set "FE/Integration=reduced"
     --set "Geometry/Mesh/Mesh size=0.012"
     --set "Coupling/Particles per cell edge=3"
     --set "Coupling/Overlap width=0.0128"
     --set "Projectile/Striking velocity=749"
     ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-3d-quarter-coupled.prm)

file(GLOB SPALL_HANCHAK_SCENES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-*MPa-*.prm)
foreach(scene ${SPALL_HANCHAK_SCENES})
  get_filename_component(scene_name ${scene} NAME_WE)
  set(size)
  if(scene_name MATCHES "-3d-")
    set(size --set "Geometry/Mesh/Mesh size=0.01")
    spall_cli_test(validate_${scene_name}_as_shipped
      --stdout [=[(EFG|FE): [0-9]+ ]=]
      --stdout "${scene_name}\\.prm: valid$"
      -- ${BIN} --validate ${scene})
    set_tests_properties(cli/validate_${scene_name}_as_shipped PROPERTIES
      LABELS "cli;long" TIMEOUT 900)
  endif()
  spall_cli_test(validate_${scene_name}
    --stdout [=[(EFG|FE): [0-9]+ ]=]
    --stdout "${scene_name}\\.prm: valid$"
    -- ${BIN} --validate ${size} ${scene})
endforeach()

# Bad command lines: a plain run of the good scene must write nothing either.
spall_cli_test(set_undeclared
  --copy ${SPALL}/good/small_box.prm --exit 1
  --stderr [=[^spall: error: --set 'EFG/Dilaton=2': EFG/Dilaton: ]=]
  --stderr [=[no entry 'Dilaton' in subsection 'EFG' \(did you mean 'Dilation'\?\). the entries there are: Kernel, ]=]
  --no-output small-box-output
  -- ${BIN} --set "EFG/Dilaton=2" small_box.prm)
spall_cli_test(set_out_of_range
  --copy ${SPALL}/good/small_box.prm --exit 1
  --stderr [=[^spall: error: --set 'Material/Linear elastic/Poisson's ratio=0\.7': Material/Linear elastic/Poisson's ratio: ]=]
  --stderr [=[the value '0\.7' is not allowed. allowed: \[Double 0\.\.\.0\.5 \(inclusive\)\]]=]
  --no-output small-box-output
  -- ${BIN} --set "Material/Linear elastic/Poisson's ratio=0.7" small_box.prm)
spall_cli_test(missing_scene --exit 1
  --stderr [=[^spall: error: cannot open the scene file 'nothere\.prm': No such file or directory$]=]
  --no-output spall-output
  -- ${BIN} nothere.prm)
spall_cli_test(scene_is_directory --exit 1
  --stderr [=[^spall: error: the scene file '\.' is a directory. give a \.prm file$]=]
  --no-output spall-output
  -- ${BIN} .)
spall_cli_test(unknown_option --exit 1
  --stderr [=[^spall: error: unknown option '--frobnicate' \(see spall --help\)$]=]
  --no-output spall-output
  -- ${BIN} --frobnicate)

# A run that goes unstable (a stable-step estimate from a single power
# iteration, used without margin) is stopped by the guards: exit 2, a
# message naming the time, the particle and the quantity, and a summary
# with status "failed" next to the statistics written so far.
spall_cli_test(unstable_run_stops
  --copy ${SPALL}/good/small_box.prm
  --exit 2
  --stderr [=[^spall: the run failed: ]=]
  --stderr [=[(at time [0-9.e+-]+ s .step [0-9]+.: material update failed at particle [0-9]+ .reference position|energy balance error [0-9.e+-]+ exceeds|non-finite|faster than Time/Speed limit = [0-9.e+-]+ m/s .automatic)]=]
  --file-matches small-box-output/summary.json [=["status": "failed"]=]
  --file small-box-output/statistics.csv
  -- ${BIN} small_box.prm --set "Time/Safety factor=1"
     --set "Time/Eigenvalue iterations=1" --set "Time/End time=1e-3"
     --set "Initial conditions/Velocity expression=sin(100*x)*sin(77*y)$<SEMICOLON> 0$<SEMICOLON> 0")

# The speed guard (issue 12): the box moves rigidly at 0.1 m/s, so a limit
# of 0.05 m/s stops it at the first level, naming the node, the time and the
# limit; the automatic limit is the P-wave speed here (3 x 0.1 m/s is less),
# and summary.json records it with the fastest speed of the run.
spall_cli_test(speed_limit_stops
  --copy ${SPALL}/good/small_box.prm
  --exit 2
  --stderr [=[^spall: the run failed: a node moves at 0\.1 m/s, faster than Time/Speed limit = 0\.05 m/s, at time 0 s \(step 0\): particle [0-9]+ \(reference position \([0-9.e+-]+, [0-9.e+-]+, [0-9.e+-]+\)\)\. The model is unstable or the material leaves at an unphysical speed$]=]
  --file-matches small-box-output/summary.json [=["status": "failed"]=]
  --file-matches small-box-output/summary.json [=["speed_limit": 0\.05,]=]
  --file small-box-output/statistics.csv
  -- ${BIN} small_box.prm --set "Time/Speed limit=0.05")
spall_cli_test(speed_limit_automatic
  --copy ${SPALL}/good/small_box.prm
  --file-matches small-box-output/summary.json [=["status": "completed"]=]
  --file-matches small-box-output/summary.json [=["speed_limit": 4031\.9[0-9]*,]=]
  --file-matches small-box-output/summary.json [=["max_speed": 0\.1[0-9]*,]=]
  -- ${BIN} small_box.prm)
spall_cli_test(speed_limit_not_a_number
  --copy ${SPALL}/good/small_box.prm --exit 1
  --stderr [=[^spall: error: --set: Time/Speed limit: 'fast' is not a speed: give a non-negative number of m/s \(0 disables the guard\), or leave it empty for the automatic limit$]=]
  --no-output small-box-output
  -- ${BIN} small_box.prm --set "Time/Speed limit=fast")
# The step-collapse guard: a neo-Hookean box squeezed by a converging
# velocity stiffens, its automatic step shrinks at the tenth step, and a
# Minimum time step fraction of 1 calls any shrinking a collapse.
spall_cli_test(step_collapse_stops
  --copy ${SPALL}/good/small_box.prm
  --exit 2
  --stderr [=[^spall: the run failed: time step collapsed: the step fell to [0-9.e+-]+ s, below Time/Minimum time step fraction = 1 of the step at the start, [0-9.e+-]+ s, at time [0-9.e+-]+ s \(step 10\): the largest P-wave speed is [0-9.e+-]+ m/s at \([0-9.e+-]+, [0-9.e+-]+, [0-9.e+-]+\) \([0-9.e+-]+ m/s at the start\)]=]
  --file-matches small-box-output/summary.json [=["status": "failed"]=]
  -- ${BIN} small_box.prm --set "Material/Model name=neo-Hookean"
     --set "Initial conditions/Velocity expression=-50*(x-0.015)$<SEMICOLON> -50*(y-0.015)$<SEMICOLON> -50*(z-0.015)"
     --set "Time/Minimum time step fraction=1")

# spall material-point: one material point driven along a laboratory path.
# The CSV has the documented columns and one row for t = 0 plus one per step;
# the strain-controlled eps_xx and the time are exact, the lateral strain
# -nu eps_xx comes from Newton (converged to 1e-10, so 8 digits are checked),
# and sigma_xx is the Cauchy stress E eps_xx F_xx / det F = 3.000012e5 Pa,
# not the nominal 3e5 Pa.
set(SPALL_MP_HEADER [=[^time \[s\],eps_xx \[-\],eps_yy \[-\],eps_zz \[-\],eps_yz \[-\],eps_xz \[-\],eps_xy \[-\],sigma_xx \[Pa\],sigma_yy \[Pa\],sigma_zz \[Pa\],sigma_yz \[Pa\],sigma_xz \[Pa\],sigma_xy \[Pa\],pressure \[Pa\],von_mises \[Pa\]$]=])
spall_cli_test(material_point_run
  --copy ${SPALL}/good/material_point.prm
  --stdout [=[^wrote mp\.csv \(11 rows\)$]=]
  --file-matches mp.csv "${SPALL_MP_HEADER}"
  --file-matches mp.csv [=[^0\.000000000e\+00,0\.000000000e\+00,0\.000000000e\+00,]=]
  --file-matches mp.csv [=[^1\.000000000e-05,1\.000000000e-05,-2\.0000000[0-9]{2}e-06,-2\.0000000[0-9]{2}e-06,0\.000000000e\+00,0\.000000000e\+00,0\.000000000e\+00,3\.000012[0-9]{3}e\+05,]=]
  -- bash -c [=["$0" material-point material_point.prm || exit
n=$(wc -l < mp.csv)
if [ "$n" -ne 12 ]
then
  echo "mp.csv has $n lines, expected 12 (header, t = 0, 10 steps)"
  exit 9
fi]=] ${BIN})

# Without an interpreter that has matplotlib: an explicit message, the CSV,
# no plot, exit code 0.
spall_cli_test(material_point_no_matplotlib
  --copy ${SPALL}/good/material_point.prm
  --stderr [=[^spall material-point: NO PLOT MADE: no Python interpreter with matplotlib was found \(tried /nonexistent/python3\)\. The CSV files are written\.]=]
  --file-matches mp.csv "${SPALL_MP_HEADER}"
  -- bash -c [=[SPALL_PYTHON=/nonexistent/python3 "$0" material-point material_point.prm || exit
if [ -e mp.png ]
then
  echo "mp.png was written"
  exit 9
fi]=] ${BIN})

# A rate sweep: the rates sorted, the DIF relative to the slowest (1 for an
# elastic point), the CEB-FIP DIFs of data/README.md for
# fc = 48 MPa: 1 at the static rates (3e-6 /s tension, 30e-6 /s
# compression), the low branch at 30e-6 /s in tension, the branch above
# 30 /s at 300 /s (values from the formulas evaluated independently; 8
# digits, the CSV has 10). The peak is the Cauchy stress at eps_xx = 1e-4,
# E eps_xx (1 + 4e-5). The plots are checked where the configure step
# finds matplotlib.
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib"
  RESULT_VARIABLE SPALL_NO_MATPLOTLIB OUTPUT_QUIET ERROR_QUIET)
set(plots)
if(SPALL_NO_MATPLOTLIB EQUAL 0)
  set(plots --file sweep/mp.png --file sweep/mp-dif.png)
endif()
spall_cli_test(material_point_sweep
  --copy ${SPALL}/good/material_point_sweep.prm
  --file-matches sweep/mp.csv [=[^strain_rate \[1/s\],time \[s\],eps_xx \[-\],]=]
  --file-matches sweep/mp.csv [=[^3\.000000000e\+02,3\.333333333e-07,1\.000000000e-04,]=]
  --file-matches sweep/mp-dif.csv [=[^strain_rate \[1/s\],peak_stress \[Pa\],dif \[-\],ceb_fip_tension \[-\],ceb_fip_compression \[-\]$]=]
  --file-matches sweep/mp-dif.csv [=[^3\.000000000e-06,3\.000120[0-9]{3}e\+06,1\.000000000e\+00,1\.000000000e\+00,]=]
  --file-matches sweep/mp-dif.csv [=[^3\.000000000e-05,3\.000120[0-9]{3}e\+06,1\.000000000e\+00,1\.0621492[0-9]{2}e\+00,1\.000000000e\+00$]=]
  --file-matches sweep/mp-dif.csv [=[^3\.000000000e\+02,3\.000120[0-9]{3}e\+06,1\.000000000e\+00,3\.3106562[0-9]{2}e\+00,2\.8910205[0-9]{2}e\+00$]=]
  ${plots}
  -- ${BIN} material-point material_point_sweep.prm)

# A confinement beyond what the point can take inverts it: exit 2, a message
# naming the rate and the time, and the rows computed before written.
spall_cli_test(material_point_fails
  --copy ${SPALL}/good/material_point.prm
  --exit 2
  --stderr [=[^spall material-point: the test failed at strain rate 1 /s: material point at time [0-9.e+-]+ s .step of ]=]
  --file-matches mp.csv "${SPALL_MP_HEADER}"
  -- env SPALL_PYTHON=/nonexistent ${BIN} material-point material_point.prm
     --set "Material point/Path=triaxial compression"
     --set "Material point/Confinement pressure=1e12"
     --set "Material point/Number of steps=1"
     --set "Material point/Maximum strain=1")

# Bad material-point files: file:line, entry, what is allowed, nothing
# written.
spall_bad_scene(material_point_bad_path 7
  [=[: Material point/Path: ]=]
  [=[the value 'uniaxial tensoin' is not allowed. allowed: \[Selection uniaxial tension\|uniaxial compression\|triaxial compression\|hydrostatic compression\|pure shear\|cycles \]$]=]
  material-point)
spall_bad_scene(material_point_zero_rate 8
  [=[: Material point/Strain rate: ]=]
  [=[the strain rate must be > 0 \(1/s\). the path gives the sign$]=]
  material-point)
spall_bad_scene(material_point_unknown_entry 4
  [=[: Material point/Maximum strian: ]=]
  [=[no entry 'Maximum strian' in subsection 'Material point' \(did you mean 'Maximum strain'\?\).*\(spall material-point --print-parameters lists them all\)$]=]
  material-point)
spall_bad_scene(material_point_zero_amplitude 4
  [=[: Material point/Cycle amplitudes: ]=]
  [=[a cycle amplitude of 0 is not allowed]=]
  material-point)
spall_bad_scene(material_point_contact 3
  [=[: Effects/Contact: ]=]
  [=[Effects/Contact = true has no meaning for a single material point. only the material effects \(damage, rate effect, pressure function\) are used$]=]
  material-point)
spall_bad_scene(material_point_single_sweep_rate 4
  [=[: Material point/Strain rates: ]=]
  [=[a rate sweep needs at least two strain rates]=]
  material-point)
spall_cli_test(material_point_missing_file --exit 1
  --stderr [=[^spall: error: cannot open the material-point file 'nothere\.prm': No such file or directory$]=]
  --no-output spall-output
  -- ${BIN} material-point nothere.prm)
spall_cli_test(material_point_print_parameters
  --stdout [=[^  set Path = uniaxial tension$]=]
  --stdout [=[^  set Confinement pressure = 0$]=]
  --stdout [=[^  # zz during the axial compression\. Units: Pa\.$]=]
  -- ${BIN} material-point --print-parameters)

# The FE-only scene on 1 and 2 MPI ranks (same summary.json and statistics),
# and a coupled run refused on 2 ranks.
add_test(NAME cli/mpi_fe_ranks
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.sh ${BIN}
    ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-coupled.prm)
set_tests_properties(cli/mpi_fe_ranks PROPERTIES LABELS cli TIMEOUT 300)
# The same with reduced FE integration: its own gather and scatter by vertex
# index, ghost vertices included.
add_test(NAME cli/mpi_fe_ranks_reduced
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.sh ${BIN}
    ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-coupled.prm
    FE/Integration=reduced)
set_tests_properties(cli/mpi_fe_ranks_reduced PROPERTIES LABELS cli TIMEOUT 300)
# Subcycling on 2 ranks: the levels of the ghost nodes come from their
# owners, the cells of each level are the same on 1 and 2 ranks.
add_test(NAME cli/mpi_fe_ranks_subcycling
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.sh ${BIN}
    ${CMAKE_SOURCE_DIR}/parameter_files/free-vibration-coupled-graded.prm
    "Time/Maximum number of steps=2000")
set_tests_properties(cli/mpi_fe_ranks_subcycling PROPERTIES LABELS cli TIMEOUT 300)
# spall compare: the scene run with Discretization = coupled, efg and fe,
# each into <Output directory>/<discretization>/, and a table of the three.
# compare_bar.prm is a 480-cell coupled bar (about 100 steps each); the awk
# script has no semicolon (CMake would split the argument there). The
# checks: one row per run in the order run, each completed, with the counts
# of its discretisation (480 cells or particles; coupled has both, in
# total more than 480 because the overlap bands are covered twice); times
# and memory positive, the step loop part of the wall time; the efg and fe
# rows' relative differences are (x - x_coupled) / |x_coupled| of the
# figures in the table (to 1e-8: the CSV has 10 digits), so the table says
# what it computed; the peaks of the three agree within 4 % of each other
# (efg 3 % high, the others within 0.5 %). The peak
# |sigma_xx| at both probes is d'Alembert's rho c V = 9.84 MPa within 5 %
# (efg overshoots by 3 %, coupled and fe are within 0.5 %, at 20 cells per
# pulse length), and the arrival (half the peak) is x / c + T / 4 =
# 3.10e-5 s at probe 0 and 8.06e-5 s at probe 1 within 1.5e-6 s (about 1.3
# time steps; the discrete fronts come 0.6 us early in fe and coupled, 1.2
# us late in efg). The plot is checked where the configure step finds
# matplotlib.
set(SPALL_COMPARE_HEADER [=[^discretization,status,n_fe_cells \[-\],n_particles \[-\],n_steps \[-\],wall_time \[s\],step_loop_time \[s\],peak_memory \[MB\],max_energy_balance_error \[-\],p0_peak_abs_sxx \[Pa\],p0_peak_abs_sxx_rel_diff \[-\],p0_arrival_time \[s\],p0_arrival_time_rel_diff \[-\],p1_peak_abs_sxx \[Pa\],p1_peak_abs_sxx_rel_diff \[-\],p1_arrival_time \[s\],p1_arrival_time_rel_diff \[-\],p0_reads,p1_reads,message$]=])
# The plot (where the configure step finds matplotlib): the script says
# what it drew: no "(hatched: failed)" when nothing failed, a line style
# for the two probes that exist only, a legend entry per run and probe.
set(compare_plot)
if(SPALL_NO_MATPLOTLIB EQUAL 0)
  set(compare_plot --file compare-bar-output/compare.png
    --stdout [=[^compare-bar-output/compare\.png: title 'spall compare: compare-bar-output'. histories \(colour: run. line style: p0 -, p1 --\). legend: coupled p0, coupled p1, efg p0, efg p1, fe p0, fe p1$]=])
endif()
spall_cli_test(compare_run
  --copy ${SPALL}/good/compare_bar.prm
  --stdout [=[^spall compare: run 1 of 3: Discretization = coupled -> compare-bar-output/coupled/$]=]
  --stdout [=[^spall compare: run 2 of 3: Discretization = efg -> compare-bar-output/efg/$]=]
  --stdout [=[^spall compare: run 3 of 3: Discretization = fe -> compare-bar-output/fe/$]=]
  --file-matches compare-bar-output/compare.csv "${SPALL_COMPARE_HEADER}"
  --file-matches compare-bar-output/compare.md [=[^\| discretization \| status \| FE cells \| particles \| steps \| wall time \[s\] \| step loop \[s\] \| peak memory \[MB\] \| max energy balance error \| p0 peak \\\|σxx\\\| \[MPa\] \| p0 arrival \[µs\] \|]=]
  --file-matches compare-bar-output/compare.md [=[^\| fe \| completed \| 480 \| 0 \| [0-9]+ \|]=]
  --file-matches compare-bar-output/compare.md [=[^Wall time efg/coupled = [0-9.e+-]+: coupled is [0-9.e+-]+ x (cheaper|more expensive) than efg\.$]=]
  --file-matches compare-bar-output/coupled/summary.json [=["discretization": "coupled"]=]
  --file-matches compare-bar-output/efg/summary.json [=["discretization": "efg"]=]
  --file-matches compare-bar-output/fe/summary.json [=["discretization": "fe"]=]
  --file-matches compare-bar-output/fe/summary.json [=["status": "completed"]=]
  --file-matches compare-bar-output/efg/overrides.txt [=[^--set "Output/Output directory=compare-bar-output/efg"$]=]
  --file compare-bar-output/fe/probes.csv
  --file-matches compare-bar-output/compare.csv [=[^coupled,completed,.*,FE,FE,$]=]
  --file-matches compare-bar-output/compare.csv [=[^efg,completed,.*,particles,particles,$]=]
  --file-matches compare-bar-output/compare.csv [=[^fe,completed,.*,FE,FE,$]=]
  --file-matches compare-bar-output/compare.md [=[ \| p0: FE, p1: FE \|$]=]
  ${compare_plot}
  -- bash -c [=["$0" compare compare_bar.prm || exit
awk -F, '
  function near(x, y, tol) { return x - y <= tol && y - x <= tol }
  function abs(x) { return x < 0 ? -x : x }
  function rel(x, ref) { return (x - ref) / abs(ref) }
  NR == 1 { next }
  NR == 2 {
    p0 = $10
    a0 = $12
    p1 = $14
    a1 = $16
  }
  {
    n++
    expected = n == 1 ? "coupled" : n == 2 ? "efg" : "fe"
    if ($1 != expected || $2 != "completed") bad = bad " row " n ": " $1 " " $2
    if ($1 == "efg" && ($3 != 0 || $4 != 480)) bad = bad " efg counts"
    if ($1 == "fe" && ($3 != 480 || $4 != 0)) bad = bad " fe counts"
    if ($1 == "coupled" && ($3 <= 0 || $4 <= 0 || $3 >= 480 || $3 + $4 <= 480))
      bad = bad " coupled counts"
    if (!($5 > 50 && $6 > 0 && $7 > 0 && $7 <= $6 && $8 > 0))
      bad = bad " " $1 " costs"
    if ($1 != "coupled" && !(near($11, rel($10, p0), 1e-8) &&
        near($13, rel($12, a0), 1e-8) && near($15, rel($14, p1), 1e-8) &&
        near($17, rel($16, a1), 1e-8)))
      bad = bad " " $1 " differences " $11 " " $13 " " $15 " " $17
    if ($1 != "coupled" && !(abs($11) < 0.04 && abs($15) < 0.04))
      bad = bad " " $1 " peaks differ from coupled by " $11 " " $15
    if (!near($10, 9.84e6, 0.05 * 9.84e6) || !near($14, 9.84e6, 0.05 * 9.84e6))
      bad = bad " " $1 " peaks " $10 " " $14
    if (!near($12, 3.10e-5, 1.5e-6) || !near($16, 8.06e-5, 1.5e-6))
      bad = bad " " $1 " arrivals " $12 " " $16
  }
  END {
    if (n != 3) bad = bad " " n " data rows, expected 3"
    if (bad != "") {
      print "compare.csv:" bad
      exit 9
    }
  }' compare-bar-output/compare.csv]=] ${BIN})
set_tests_properties(cli/compare_run PROPERTIES TIMEOUT 300)

# Without an interpreter that has matplotlib: an explicit message, the CSV
# and the Markdown table, no plot, exit code 0.
spall_cli_test(compare_no_matplotlib
  --copy ${SPALL}/good/compare_bar.prm
  --stderr [=[^spall compare: NO PLOT MADE: no Python interpreter with matplotlib was found \(tried /nonexistent/python3\)\. compare\.csv and compare\.md are written\.]=]
  --file-matches compare-bar-output/compare.csv "${SPALL_COMPARE_HEADER}"
  --file compare-bar-output/compare.md
  -- bash -c [=[SPALL_PYTHON=/nonexistent/python3 "$0" compare compare_bar.prm || exit
if [ -e compare-bar-output/compare.png ]
then
  echo "compare.png was written"
  exit 9
fi]=] ${BIN})
set_tests_properties(cli/compare_no_matplotlib PROPERTIES TIMEOUT 300)

# The plot script itself: a failed run's bar is hatched and only then does
# the title say so (the compare.csv of a run with efg marked failed); run
# with an interpreter whose matplotlib cannot be imported (a stand-in
# package on PYTHONPATH that raises ImportError), it stops with exit
# status 1 and says so instead of a traceback.
if(SPALL_NO_MATPLOTLIB EQUAL 0)
  spall_cli_test(plot_compare_failed_title
    --copy ${SPALL}/good/compare_bar.prm
    --stdout [=[^failed/compare\.png: title 'spall compare: failed \(hatched: failed\)'. ]=]
    -- bash -c [=[SPALL_PYTHON=/nonexistent "$0" compare compare_bar.prm > /dev/null || exit
cp -r compare-bar-output failed
sed -i 's/^efg,completed,/efg,failed,/' failed/compare.csv
/usr/bin/python3 "$1" failed]=] ${BIN} ${CMAKE_SOURCE_DIR}/scripts/plot_compare.py)
  set_tests_properties(cli/plot_compare_failed_title PROPERTIES TIMEOUT 300)
endif()
spall_cli_test(plot_scripts_without_matplotlib
  --stderr [=[^plot_compare\.py: NO PLOT MADE: matplotlib is not installed for .*python.*. run the script with an interpreter that has it]=]
  --stderr [=[^plot_sweep\.py: NO PLOT MADE: matplotlib is not installed]=]
  --stderr [=[^plot_material_point\.py: NO PLOT MADE: matplotlib is not installed]=]
  --stderr [=[^plot_cracks\.py: NO PLOT MADE: matplotlib is not installed]=]
  --stderr [=[^plot_ensemble\.py: NO PLOT MADE: matplotlib is not installed]=]
  --stderr [=[^plot_study\.py: NO PLOT MADE: matplotlib is not installed]=]
  -- bash -c [=[mkdir -p fake/matplotlib
echo 'raise ImportError("matplotlib hidden by the test")' > fake/matplotlib/__init__.py
for script in plot_compare plot_sweep plot_material_point plot_cracks plot_ensemble plot_study
do
  PYTHONPATH=fake python3 "$0/$script.py" .
  status=$?
  if [ $status -ne 1 ]
  then
    echo "$script.py: exit status $status, expected 1"
    exit 9
  fi
done
exit 0]=] ${CMAKE_SOURCE_DIR}/scripts)

# A damage scene: the table has the dissipated energy and the damaged
# volume of each run (the bar with the viscous damage model of the 48 MPa
# concrete, damage on; the 1 m/s pulse stays below the damage threshold,
# so both are 0, but written).
spall_cli_test(compare_damage_columns
  --copy ${SPALL}/good/compare_bar.prm
  --file-matches compare-bar-output/compare.csv [=[,p0_reads,p1_reads,dissipated_energy \[J\],damaged_volume \[m\^3\],message$]=]
  --file-matches compare-bar-output/compare.csv [=[^coupled,completed,.*,FE,FE,[0-9.e+-]+,[0-9.e+-]+,$]=]
  --file-matches compare-bar-output/compare.csv [=[^efg,completed,.*,particles,particles,[0-9.e+-]+,[0-9.e+-]+,$]=]
  --file-matches compare-bar-output/compare.md [=[\| dissipated energy \[J\] \| damaged volume \[m\^3\] \|$]=]
  --file-matches compare-bar-output/fe/summary.json [=["damaged_volume": ]=]
  -- env SPALL_PYTHON=/nonexistent ${BIN} compare compare_bar.prm
     --set "Material/Model name=viscous damage"
     --set "Material/Viscous damage/Preset=hanchak 48 MPa"
     --set "Effects/Damage=true")
set_tests_properties(cli/compare_damage_columns PROPERTIES TIMEOUT 300)

# A cylinder region: fe and coupled cannot mesh it (an input error of theirs
# only), efg runs. Exit 2, the two failed rows with the message, the efg row
# completed with its own summary, nothing written for the failed two.
spall_cli_test(compare_partial_failure
  --copy ${SPALL}/good/compare_cylinder.prm
  --exit 2
  --stderr [=[^spall compare: not every run completed. the table in compare-cylinder-output/compare\.md says which and why$]=]
  --stderr [=[^spall compare: the fe run failed: compare_cylinder\.prm:9: Geometry/Region: Discretization = fe needs Region = box or mesh]=]
  --stdout [=[^  coupled: not valid: compare_cylinder\.prm:9: Geometry/Region: Discretization = coupled needs Region = box or mesh]=]
  --file-matches compare-cylinder-output/compare.csv [=[^discretization,status,.*,final_kinetic_energy \[J\],final_kinetic_energy_rel_diff \[-\],final_internal_energy \[J\],final_internal_energy_rel_diff \[-\],message$]=]
  --file-matches compare-cylinder-output/compare.csv [=[^coupled,failed,,,,,,,,,,,,compare_cylinder\.prm:9: Geometry/Region: Discretization = coupled needs Region = box or mesh]=]
  --file-matches compare-cylinder-output/compare.csv [=[^efg,completed,0,[1-9][0-9]*,[1-9][0-9]*,]=]
  --file-matches compare-cylinder-output/compare.csv [=[^fe,failed,,,,,,,,,,,,compare_cylinder\.prm:9: Geometry/Region: Discretization = fe needs]=]
  --file-matches compare-cylinder-output/compare.md [=[^Wall time efg/coupled: – \(the coupled run failed\)\.$]=]
  --file-matches compare-cylinder-output/efg/summary.json [=["status": "completed"]=]
  -- bash -c [=[SPALL_PYTHON=/nonexistent "$0" compare compare_cylinder.prm
status=$?
for d in coupled fe
do
  if [ -e compare-cylinder-output/$d ]
  then
    echo "compare-cylinder-output/$d was written"
    exit 9
  fi
done
exit $status]=] ${BIN})

# Runs that fail in the time loop (an energy error bound below the 3e-3
# that all three reach by step 11): each is still run after the one before
# failed, exit 2, each failure on stderr, the rows have the figures of the
# summary written at the failure and the message, quoted (it has commas).
spall_cli_test(compare_runs_fail
  --copy ${SPALL}/good/compare_bar.prm --exit 2
  --stderr [=[^spall compare: the coupled run failed: energy balance error [0-9.e+-]+ exceeds Time/Energy error bound = 0\.001]=]
  --stderr [=[^spall compare: the efg run failed: energy balance error]=]
  --stderr [=[^spall compare: the fe run failed: energy balance error]=]
  --file-matches compare-bar-output/compare.csv [=[^coupled,failed,468,48,[0-9]+,[^,]+,[^,]+,[^,]+,[^,]+,.*,"energy balance error [0-9.e+-]+ exceeds Time/Energy error bound = 0\.001 at time [0-9.e+-]+ s \(step [0-9]+\): kinetic [0-9.e+-]+ J, internal]=]
  --file-matches compare-bar-output/compare.csv [=[^fe,failed,480,0,]=]
  --file-matches compare-bar-output/coupled/summary.json [=["status": "failed"]=]
  --file-matches compare-bar-output/efg/summary.json [=["status": "failed"]=]
  --file-matches compare-bar-output/fe/summary.json [=["status": "failed"]=]
  -- env SPALL_PYTHON=/nonexistent ${BIN} compare compare_bar.prm
     --set "Time/Energy error bound=1e-3")

# Bad input for all three: exit 1 before anything runs, located as usual.
# A parse error (the scene's pattern check) ...
spall_cli_test(compare_negative_density
  --copy ${SPALL}/bad/negative_density.prm --exit 1
  --stderr [=[^spall: error: negative_density\.prm:16: Material/Linear elastic/Density: the value '-2440' is not allowed]=]
  --no-output negative_density-output
  -- ${BIN} compare negative_density.prm)
# ... and one that each discretisation's validation finds (a probe point
# outside the body): the first error as usual, the others after it.
spall_cli_test(compare_probe_outside
  --copy ${SPALL}/bad/compare_probe_outside.prm --exit 1
  --stderr [=[^spall: error: compare_probe_outside\.prm:54: Output/Probe points: probe 1 at \(0\.5, 0\.015\) lies outside the body \(in no FE or particle cell. the body's bounding box is \(0, 0\) to \(0\.4, 0\.03\)]=]
  --stderr [=[^spall: error: with Discretization = efg: compare_probe_outside\.prm:54: Output/Probe points: probe 1 at \(0\.5, 0\.015\) lies outside the body \(in no particle cell.]=]
  --stderr [=[^spall: error: with Discretization = fe: compare_probe_outside\.prm:54: Output/Probe points: probe 1 at \(0\.5, 0\.015\) lies outside the body \(in no FE cell.]=]
  --no-output compare_probe_outside-output
  -- ${BIN} compare compare_probe_outside.prm)
# The discretisation is compare's to set.
spall_cli_test(compare_set_discretization
  --copy ${SPALL}/good/compare_bar.prm --exit 1
  --stderr [=[^spall: error: --set 'Discretization=fe': spall compare runs the scene with every Discretization \(coupled, efg, fe\) itself. drop this --set$]=]
  --no-output compare-bar-output
  -- ${BIN} compare --set Discretization=fe compare_bar.prm)

# spall sweep: the sphere of parameter_files/sphere-rebound-axisymmetric.prm
# struck at 3, 5 and 8 m/s for 20 us (about 130 steps each; the sphere is
# still in contact, so none perforates and the ballistic limit is "not
# known, above 8 m/s"). check_sweep.py: one row per velocity in order, each
# completed, with the run's own Vs, Vr, perforation and wall time from its
# summary.json (to the CSV's ten digits), and sweep.json with the same
# velocities and the keys of the fit. The reference band and the (made-up)
# points of good/sweep_points.csv go into sweep.json for the plot, which is
# checked where the configure step finds matplotlib.
set(SPALL_SPHERE ${CMAKE_SOURCE_DIR}/parameter_files/sphere-rebound-axisymmetric.prm)
set(SPALL_SWEEP_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py)
set(SPALL_SWEEP_SHORT --set "Time/End time=2e-5" --set "Output/Write particles=false"
  --set "Output/Test mode=true" --set "Output/Statistics interval=10")
set(sweep_plot)
if(SPALL_NO_MATPLOTLIB EQUAL 0)
  set(sweep_plot --file sphere-rebound-axisymmetric/sweep.png)
endif()
spall_cli_test(sweep_run
  --copy ${SPALL_SPHERE} --copy ${SPALL}/good/sweep_points.csv
  --stdout [=[^spall sweep: run 1 of 3: Vs = 3 m/s -> sphere-rebound-axisymmetric/v3/$]=]
  --stdout [=[^spall sweep: run 3 of 3: Vs = 8 m/s -> sphere-rebound-axisymmetric/v8/$]=]
  --stdout [=[^  ballistic limit: not known \(no run perforated: the limit lies above 8 m/s\)$]=]
  --file-matches sphere-rebound-axisymmetric/sweep.csv [=[^striking_velocity \[m/s\],residual_velocity \[m/s\],perforated,status,wall_time \[s\],max_penetration \[m\],directory,message$]=]
  --file-matches sphere-rebound-axisymmetric/sweep.csv [=[^5\.000000000e\+00,[0-9.e+-]+,false,completed,[0-9.e+-]+,[0-9.e+-]+,sphere-rebound-axisymmetric/v5,$]=]
  --file-matches sphere-rebound-axisymmetric/sweep.json [=["recht_ipson": null,]=]
  --file-matches sphere-rebound-axisymmetric/sweep.json [=["ballistic_limit": null,]=]
  --file-matches sphere-rebound-axisymmetric/sweep.json [=["reference_band": \[4\.0, 6\.0\],]=]
  --file-matches sphere-rebound-axisymmetric/sweep.json [=["citation": \["cli test input, not a measurement", "cli test input, not a measurement"\]]=]
  --file-matches sphere-rebound-axisymmetric/v8/overrides.txt [=[^--set "Projectile/Striking velocity=8"$]=]
  ${sweep_plot}
  -- bash -c [=["$0" sweep --set "Sweep/Striking velocities=3, 5, 8" "${@:2}" sphere-rebound-axisymmetric.prm || exit
python3 "$1" sphere-rebound-axisymmetric 3 5 8]=] ${BIN} ${SPALL_SWEEP_CHECK}
     ${SPALL_SWEEP_SHORT}
     --set "Sweep/Reference ballistic limit band=4, 6"
     --set "Sweep/Experimental data=sweep_points.csv")

# Under mpirun with 2 ranks: rank 0 runs 3 and 8 m/s, rank 1 5 m/s, each a
# serial run, and the residual velocities are those of the serial sweep
# exactly (the same runs; only where they run differs).
spall_cli_test(sweep_mpi
  --copy ${SPALL_SPHERE}
  --stdout [=[^spall sweep: run 2 of 3: Vs = 5 m/s -> mpi/v5/ \(rank 1\)$]=]
  --stdout [=[^  valid. 3 striking velocities on 2 MPI ranks]=]
  -- bash -c [=[export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
args=(--set "Sweep/Striking velocities=3, 5, 8" --threads 1 "${@:2}" sphere-rebound-axisymmetric.prm)
SPALL_PYTHON=/nonexistent "$0" sweep --set "Output/Output directory=serial" "${args[@]}" || exit
SPALL_PYTHON=/nonexistent mpirun --oversubscribe -np 2 "$0" sweep --set "Output/Output directory=mpi" "${args[@]}" || exit
python3 "$1" mpi 3 5 8 --same-as serial]=] ${BIN} ${SPALL_SWEEP_CHECK}
     ${SPALL_SWEEP_SHORT})
set_tests_properties(cli/sweep_mpi PROPERTIES TIMEOUT 120)

# Without an interpreter that has matplotlib: an explicit message, the
# tables, no plot, exit code 0.
spall_cli_test(sweep_no_matplotlib
  --copy ${SPALL_SPHERE}
  --stderr [=[^spall sweep: NO PLOT MADE: no Python interpreter with matplotlib was found \(tried /nonexistent/python3\)\. sweep\.csv and sweep\.json are written\.]=]
  --file sphere-rebound-axisymmetric/sweep.csv
  --file sphere-rebound-axisymmetric/sweep.json
  -- bash -c [=[SPALL_PYTHON=/nonexistent/python3 "$0" sweep "${@:1}" sphere-rebound-axisymmetric.prm || exit
if [ -e sphere-rebound-axisymmetric/sweep.png ]
then
  echo "sweep.png was written"
  exit 9
fi]=] ${BIN} --set "Sweep/Striking velocities=5" ${SPALL_SWEEP_SHORT})

# Bad sweeps: exit 1, a located message, nothing written.
spall_cli_test(sweep_no_velocities
  --copy ${SPALL_SPHERE} --exit 1
  --stderr [=[^spall: error: sphere-rebound-axisymmetric\.prm \(entry 'Sweep/Striking velocities' not set: default value\): Sweep/Striking velocities: spall sweep needs the velocities to run: set Sweep/Striking velocities = v1, v2, \.\.\. \(m/s\) in the scene or with --set$]=]
  --no-output sphere-rebound-axisymmetric
  -- ${BIN} sweep sphere-rebound-axisymmetric.prm)
spall_cli_test(sweep_no_projectile
  --copy ${SPALL}/good/small_box.prm --exit 1
  --stderr [=[^spall: error: small_box\.prm \(entry 'Effects/Contact' not set: default value\): Effects/Contact: spall sweep varies the striking velocity of the projectile, and this scene has none: set Effects/Contact = true and describe the projectile in subsection Projectile$]=]
  --no-output small-box-output
  -- ${BIN} sweep --set "Sweep/Striking velocities=3" small_box.prm)
spall_cli_test(sweep_set_striking_velocity
  --copy ${SPALL_SPHERE} --exit 1
  --stderr [=[^spall: error: --set 'Projectile/Striking velocity=10': spall sweep sets the striking velocity of each run from Sweep/Striking velocities. drop this --set]=]
  --no-output sphere-rebound-axisymmetric
  -- ${BIN} sweep --set "Sweep/Striking velocities=3" --set "Projectile/Striking velocity=10" sphere-rebound-axisymmetric.prm)
spall_cli_test(sweep_duplicate_velocity
  --copy ${SPALL_SPHERE} --exit 1
  --stderr [=[^spall: error: --set: Sweep/Striking velocities: 5 m/s is given twice. give each velocity once$]=]
  --no-output sphere-rebound-axisymmetric
  -- ${BIN} sweep --set "Sweep/Striking velocities=3, 5, 5" sphere-rebound-axisymmetric.prm)
spall_cli_test(sweep_bad_csv
  --copy ${SPALL_SPHERE} --copy ${SPALL}/bad/sweep_points_bad.csv --exit 1
  --stderr [=[^spall: error: sweep_points_bad\.csv:3: residual_velocity: 'fast' is not a finite number \(m/s\) \(the file of Sweep/Experimental data, --set\)$]=]
  --no-output sphere-rebound-axisymmetric
  -- ${BIN} sweep --set "Sweep/Striking velocities=3" --set "Sweep/Experimental data=sweep_points_bad.csv" sphere-rebound-axisymmetric.prm)
spall_cli_test(sweep_missing_scene --exit 1
  --stderr [=[^spall: error: sweep needs a scene file: spall sweep SCENE\.prm$]=]
  --no-output spall-output
  -- ${BIN} sweep)

# Projectile/End at exit: the 48 MPa axisymmetric scene at 5 mm and 1058 m/s
# ends when the projectile has left the slab (about 0.33 ms), long before its
# End time of 1 ms, and says so.
spall_cli_test(hanchak_end_at_exit
  --file-matches hanchak-48MPa-axisymmetric-coupled/summary.json [=["status": "completed"]=]
  --file-matches hanchak-48MPa-axisymmetric-coupled/summary.json [=["message": "the projectile left the target at t = 0\.000[0-9]+ s \(Projectile/End at exit\)"]=]
  --file-matches hanchak-48MPa-axisymmetric-coupled/summary.json [=["perforated": true]=]
  --file-matches hanchak-48MPa-axisymmetric-coupled/summary.json [=["simulated_time": 0\.000[2-5][0-9]*]=]
  -- ${BIN} ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-coupled.prm
     --set "Geometry/Mesh/Mesh size=0.005" --set "Projectile/Striking velocity=1058"
     --set "Output/Test mode=true" --set "Output/Write particles=false"
     --set "Output/Write FE mesh=false")

# spall ensemble on good/ensemble_sphere.prm: 4 samples of a sphere's
# striking velocity and the block's Young's modulus (Monte Carlo, seed 5)
# and the deterministic run, about 0.5 s per run. samples.csv has no wall
# time in Test mode, so it depends on the runs' results alone: on 1 and on
# 2 MPI ranks (rank 1 computes runs 2 and 4) it is the same byte for byte;
# with another seed every sampled value differs (cmp must fail, and no
# value of the first file occurs in the second).
set(SPALL_ENSEMBLE ${SPALL}/good/ensemble_sphere.prm)
set(SPALL_SAMPLES_HEADER [=[^sample,Projectile/Striking velocity,Material/Linear elastic/Young's modulus,striking_velocity \[m/s\],residual_velocity \[m/s\],perforated,status,wall_time \[s\],message$]=])
spall_cli_test(ensemble_mpi_same_samples
  --copy ${SPALL_ENSEMBLE}
  --stdout [=[^spall ensemble: run 2 of 5: sample 0 -> mpi/sample-0/ \(rank 1\)$]=]
  --stdout [=[^  valid. 4 samples \(monte carlo, seed 5\) of Projectile/Striking velocity ~ normal\(5, 0\.5\). Material/Linear elastic/Young's modulus ~ lognormal\(2000000000, 0\.1\). 1 striking velocity, 5 runs on 2 MPI ranks]=]
  --file-matches serial/samples.csv "${SPALL_SAMPLES_HEADER}"
  --file-matches serial/samples.csv [=[^3,[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+,false,completed,,$]=]
  --file-matches mpi/ensemble.json [=["n_finished": 4,]=]
  --file-matches mpi/sample-3/overrides.txt [=[^--set "Projectile/Striking velocity=[0-9.]+"$]=]
  -- bash ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble.sh mpi ${BIN} ensemble_sphere.prm)
set_tests_properties(cli/ensemble_mpi_same_samples PROPERTIES TIMEOUT 120)

# Resume (check_ensemble.sh resume): a first invocation stopped by
# Stochastic/Run limit = 3 (the deterministic run, samples 0 and 1), then
# the same command without the limit: it says the three are done and does
# not run them again (no "-> resume/sample-0/" line), runs samples 2 and
# 3, and gives the same samples.csv as an uninterrupted ensemble. A third
# invocation recomputes nothing.
spall_cli_test(ensemble_resume_run_limit
  --copy ${SPALL_ENSEMBLE}
  --stdout [=[^spall ensemble: sample 1: already done, not recomputed \(resume/sample-1/summary\.json\)$]=]
  --stdout [=[^spall ensemble: run 2 of 2: sample 3 -> resume/sample-3/$]=]
  -- bash ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble.sh resume ${BIN} ensemble_sphere.prm)
set_tests_properties(cli/ensemble_resume_run_limit PROPERTIES TIMEOUT 120)

# Killed midway: the ensemble is sent SIGKILL as soon as sample 0 has
# finished; run again, it reports at least the finished runs as done,
# recomputes the rest and gives the samples.csv of an uninterrupted
# ensemble.
spall_cli_test(ensemble_killed_and_resumed
  --copy ${SPALL_ENSEMBLE}
  --stdout [=[^spall ensemble: sample 0: already done, not recomputed \(killed/sample-0/summary\.json\)$]=]
  -- bash ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble.sh killed ${BIN} ensemble_sphere.prm)
set_tests_properties(cli/ensemble_killed_and_resumed PROPERTIES TIMEOUT 120)

# Bad ensembles: exit 1, located at Stochastic/Parameters, nothing written.
spall_bad_scene(ensemble_unknown_entry 43 "Stochastic/Parameters: parameter 2 \\(Material/Linear elastic/Youngs modulus\\): "
  "no entry 'Youngs modulus' in subsection 'Material/Linear elastic' \\(did you mean 'Young's modulus'\\?\\)" ensemble)
spall_bad_scene(ensemble_negative_sd 43 "Stochastic/Parameters: parameter 1 "
  "'normal\\(5, -0\\.5\\)': the standard deviation sd = -0\\.5 must be > 0" ensemble)
spall_cli_test(ensemble_no_parameters
  --copy ${SPALL_SPHERE} --exit 1
  --stderr [=[^spall: error: sphere-rebound-axisymmetric\.prm \(entry 'Stochastic/Parameters' not set: default value\): Stochastic/Parameters: spall ensemble needs the entries to sample]=]
  --no-output sphere-rebound-axisymmetric
  -- ${BIN} ensemble sphere-rebound-axisymmetric.prm)
spall_cli_test(ensemble_set_sampled_entry
  --copy ${SPALL_ENSEMBLE} --exit 1
  --stderr [=[^spall: error: --set 'Projectile/Striking velocity=3': spall ensemble samples this entry \(Stochastic/Parameters\). drop this --set$]=]
  --no-output ensemble-sphere
  -- ${BIN} ensemble --set "Projectile/Striking velocity=3" ensemble_sphere.prm)
spall_cli_test(ensemble_sample_and_sweep_velocity
  --copy ${SPALL_ENSEMBLE} --exit 1
  --stderr [=[^spall: error: ensemble_sphere\.prm:47: Stochastic/Parameters: parameter 1 \(Projectile/Striking velocity\): the velocity is also swept]=]
  --no-output ensemble-sphere
  -- ${BIN} ensemble --set "Sweep/Striking velocities=3, 5" ensemble_sphere.prm)
# Two striking velocities and a Latin hypercube: the runs go to v3/ and
# v5/, samples.csv has 4 rows per velocity with the run's own Vs, and
# ensemble.json one object per velocity with the deterministic run; the
# plots where the configure step finds matplotlib.
set(ensemble_plots)
if(SPALL_NO_MATPLOTLIB EQUAL 0)
  set(ensemble_plots --file ensemble-sphere/ensemble-band.png --file ensemble-sphere/running-mean.png)
endif()
spall_cli_test(ensemble_sweep_latin_hypercube
  --copy ${SPALL_ENSEMBLE}
  --stdout [=[^spall ensemble: run 10 of 10: sample 3 at Vs = 5 m/s -> ensemble-sphere/v5/sample-3/$]=]
  --file ensemble-sphere/v3/deterministic/summary.json
  --file-matches ensemble-sphere/v5/sample-2/overrides.txt [=[^--set "Projectile/Striking velocity=5"$]=]
  --file-matches ensemble-sphere/samples.csv [=[^3,[0-9.e+-]+,3\.000000000e\+00,[0-9.e+-]+,false,completed,,$]=]
  --file-matches ensemble-sphere/samples.csv [=[^3,[0-9.e+-]+,5\.000000000e\+00,[0-9.e+-]+,false,completed,,$]=]
  --file-matches ensemble-sphere/ensemble.json [=["sampling": "latin hypercube",]=]
  --file-matches ensemble-sphere/ensemble.json [=["v3": {]=]
  --file-matches ensemble-sphere/ensemble.json [=["v5": {]=]
  --file-matches ensemble-sphere/ensemble.json [=["within_p5_p95": true]=]
  --file-matches ensemble-sphere/running_mean.csv [=[^5\.000000000e\+00,4,]=]
  ${ensemble_plots}
  -- ${BIN} ensemble --set "Sweep/Striking velocities=3, 5" --set "Stochastic/Parameters=Material/Linear elastic/Young's modulus: lognormal(2e9, 0.1)"
     --set "Stochastic/Sampling=latin hypercube" ensemble_sphere.prm)

# spall study on the 2D EFG wave bar (parameter_files/wave-bar-efg-2d.prm)
# at 4 spacings, 0.02 to 0.0025 m (100 to 6400 particles, about 3 s in
# all): the quantity is the external work the prescribed velocity pulse
# does on the bar, whose exact value is rho c V^2 A 3T/8 = 7.378516 J
# (d'Alembert: the impedance rho c = 9.838021e6 Pa s/m, A = 0.04 m^2, the
# integral of sin^4 over the pulse duration T = 5e-5 s). Measured: errors
# 0.23, 0.037, 0.0084, 0.0020 J, fitted order 2.3, Richardson order 2.2
# (second order, as central differences and the linear-complete EFG
# field should give). Asserted: orders within [1.5, 3] (a first-order or
# an error that does not converge fails), |error| falling with the
# spacing, the study's numbers those of the runs, the Pareto flags right;
# then the same runs without the analytic value (not recomputed: the
# study resumes) against the Richardson extrapolation.
set(study_plot)
if(SPALL_NO_MATPLOTLIB EQUAL 0)
  set(study_plot --file wave-bar-efg-2d/study.png)
endif()
spall_cli_test(study_wave_bar
  --copy ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-efg-2d.prm
  --stdout [=[^spall study: wave-bar-efg-2d\.prm: checking the scene: valid. 1 series x 4 spacings = 4 runs$]=]
  --stdout [=[^spall study: efg, Geometry/Particle spacing = 0\.0025: already done, not recomputed]=]
  --file-matches wave-bar-efg-2d/study.csv [=[^series,discretization,zone,spacing \[m\],status,summary:external_work,error,relative_error \[-\],wall_time \[s\],peak_memory \[MB\],n_particles \[-\],n_fe_cells \[-\],n_steps \[-\],pareto,directory,message$]=]
  --file-matches wave-bar-efg-2d/study.csv [=[^efg,efg,,2\.500000000e-03,completed,7\.38[0-9]+e\+00,[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+,6400,0,[0-9]+,(true|false),wave-bar-efg-2d/efg/h0\.0025,$]=]
  ${study_plot}
  -- bash -c [=[args=(--threads 1 --set "Study/Spacings=0.02, 0.01, 0.005, 0.0025"
  --set "Study/Quantity of interest=summary:external_work"
  --set "Output/Write particles=false" --set "Output/Test mode=true" wave-bar-efg-2d.prm)
"$0" study --set "Study/Analytic value=7.378516" "${args[@]}" > analytic.log 2>&1 || {
  cat analytic.log
  exit 9
}
python3 "$1" wave-bar-efg-2d 4 1.5 3 --analytic 7.378516 || exit
"$0" study "${args[@]}" || exit
python3 "$1" wave-bar-efg-2d 4 1.5 3]=] ${BIN} ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py)
set_tests_properties(cli/study_wave_bar PROPERTIES TIMEOUT 120)
spall_cli_test(study_too_few_spacings
  --copy ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-efg-2d.prm --exit 1
  --stderr [=[^spall: error: --set: Study/Spacings: spall study needs at least 3 spacings]=]
  --no-output wave-bar-efg-2d
  -- ${BIN} study --set "Study/Spacings=0.02, 0.01" wave-bar-efg-2d.prm)
spall_cli_test(study_set_resolution
  --copy ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-efg-2d.prm --exit 1
  --stderr [=[^spall: error: --set 'Geometry/Particle spacing=0\.01': spall study sets it in every run \(subsection Study\). drop this --set$]=]
  --no-output wave-bar-efg-2d
  -- ${BIN} study --set "Study/Spacings=0.02, 0.01, 0.005" --set "Geometry/Particle spacing=0.01" wave-bar-efg-2d.prm)

# EFG/Force blocks: a fracture run of pure EFG (the 48 MPa axisymmetric
# scene at 1 cm, 1058 m/s, about 2 s) gives the same residual velocity to
# the last digit on both cores, on one core (taskset) and with one thread:
# the force sums do not follow the machine (a fracture run amplifies their
# round-off to about 1 % of Vr).
add_test(NAME cli/efg_result_independent_of_cores
  COMMAND sh -c "set -e
    run() { d=$1; shift; \"$@\" ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-efg.prm --set 'Geometry/Mesh/Mesh size=0.01' --set 'Projectile/Striking velocity=1058' --set 'Output/Write particles=false' --set \"Output/Output directory=$d\" > $d.log 2>&1; grep '\"residual_velocity\"' $d/summary.json; }
    a=$(run cores2 ${BIN})
    b=$(run core1 taskset -c 0 ${BIN})
    c=$(run thread1 ${BIN} --threads 1)
    echo \"$a | $b | $c\"
    test -n \"$a\" && test \"$a\" = \"$b\" && test \"$a\" = \"$c\"")
set_tests_properties(cli/efg_result_independent_of_cores PROPERTIES
  LABELS cli TIMEOUT 300
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# summary.json counts the FE degrees of freedom: the wave bar as fe is
# 100 x 4 x 4 cells of 1 cm, 101 x 5 x 5 = 2,525 vertices, 3 DoFs each;
# as efg it has none.
spall_cli_test(n_fe_dofs
  --file-matches fe/summary.json [=["n_fe_dofs": 7575,]=]
  --file-matches efg/summary.json [=["n_fe_dofs": 0,]=]
  -- bash -c [=[for d in fe efg
do "$0" "$1" --set "Discretization=$d" --set "Time/End time=1e-5" --set "Output/Output directory=$d" --set "Output/Test mode=true" --set "Output/Write particles=false" --set "Output/Write FE mesh=false" || exit
done]=]
  ${BIN} ${CMAKE_SOURCE_DIR}/parameter_files/wave-bar-efg.prm)

# spall ensemble with a random field and no scalar parameter: each sample
# runs its own realisation (Stochastic/Field sample = i, in its
# overrides.txt), the deterministic run none, and the realisations give
# different residual velocities (the 48 MPa axisymmetric scene at 5 mm).
spall_cli_test(ensemble_random_field
  --file-matches ens/v434/sample-1/overrides.txt [=[^--set "Stochastic/Field sample=1"$]=]
  --file-matches ens/v434/sample-1/summary.json [=["status": "completed"]=]
  -- bash -c [=["$0" ensemble --threads 1 "$1" --set "Stochastic/Parameters=" --set "Stochastic/Random fields=Material/Viscous damage/Tensile strength: lognormal(3.53e6, 0.18), 0.02" --set "Stochastic/Number of samples=2" --set "Sweep/Striking velocities=434" --set "Geometry/Mesh/Mesh size=0.005" --set "Output/Output directory=ens" --set "Output/Write particles=false" --set "Output/Write FE mesh=false" > log 2>&1 || { cat log
exit 1
}
python3 - <<'PY'
import csv
rows = list(csv.DictReader(open("ens/samples.csv")))
v = [float(r["residual_velocity [m/s]"]) for r in rows]
print("Vr of the two realisations:", v)
assert len(v) == 2 and v[0] != v[1], v
assert "Field sample" not in open("ens/v434/deterministic/overrides.txt").read()
PY]=] ${BIN} ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-ensemble.prm)

# A nearly singular MLS support (the O-grid plate at 2 cm with a strong
# radial grading, pure EFG at the default dilation) passes the moment
# matrix check but makes the stable step 254 times smaller than the
# spacing implies: a warning names EFG/Dilation; at Dilation 2 it is gone.
spall_cli_test(ill_conditioned_supports_warn
  --stderr [=[EFG/Dilation: the stable time step 1\.63e-08 s is 254 times below the particles' smallest spacing over the P-wave speed]=]
  --stdout [=[block-with-hole-curved-coupled\.prm: valid$]=]
  -- ${BIN} --validate ${CMAKE_SOURCE_DIR}/parameter_files/block-with-hole-curved-coupled.prm
     --threads 1 --set Discretization=efg --set "Geometry/Mesh/Mesh size=0.02"
     --set "Geometry/Mesh/Parameters=q=1.21")
add_test(NAME cli/ill_conditioned_supports_larger_dilation
  COMMAND sh -c "! ${BIN} --validate ${CMAKE_SOURCE_DIR}/parameter_files/block-with-hole-curved-coupled.prm --threads 1 --set Discretization=efg --set 'Geometry/Mesh/Mesh size=0.02' --set 'Geometry/Mesh/Parameters=q=1.21' --set EFG/Dilation=2 2>&1 | grep -q 'EFG/Dilation: the stable'")
set_tests_properties(cli/ill_conditioned_supports_larger_dilation PROPERTIES LABELS cli)

# A coupled run reports how far damage reached beyond its particle zone
# (summary.json far_field, the zone material's strength ratio at the FE
# points outside the band): the 48 MPa axisymmetric scene at 5 mm and
# 434 m/s damages its far field within 60 us (ratio > 1, with the warning);
# stopped at 5 us, before the waves reach the zone's edge, the far field is
# still below the threshold (no warning); pure FE (no zone) reports none.
spall_cli_test(far_field_strength_ratio
  --stderr [=[^spall: warning: at t = .* the far field \(FE\) at \(.*\) has reached .* times the damage threshold of the zone's material]=]
  -- bash -c [=[set -e
bin=$0 scene=$1
run() {
  out=$1
  shift
  "$bin" "$scene" --set "Geometry/Mesh/Mesh size=0.005" --set "Output/Test mode=true" --set "Output/Write particles=false" --set "Output/Write FE mesh=false" --set "Output/Output interval=0" --set "Output/Output directory=$out" "$@"
}
run late --set "Time/End time=6e-5"
run early --set "Time/End time=5e-6" 2> early.err
run fe --set "Discretization=fe" --set "Effects/Cracking=false" --set "Effects/Contact=false" --set "Time/End time=5e-6"
! grep -q "far field" early.err
python3 - <<'END'
import json
late = json.load(open('late/summary.json'))['far_field']
early = json.load(open('early/summary.json'))['far_field']
assert late['max_strength_ratio'] > 1, late
assert 0 <= early['max_strength_ratio'] < 1, early
assert late['position'][0] > 0.075, late   # outside the zone (x < 0.075)
assert "far_field" not in json.load(open("fe/summary.json"))
print('far field ratio: %.3g at %s, %.3g s, early %.3g' % (late['max_strength_ratio'], late['position'], late['time'], early['max_strength_ratio']))
END]=]
  ${BIN} ${CMAKE_SOURCE_DIR}/parameter_files/hanchak-48MPa-axisymmetric-coupled.prm)
