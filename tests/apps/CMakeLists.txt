# test_apps: the run drivers of the apps, cosmic::dem_run (apps/dem) and
# cosmic::rev_study_driver (apps/rev); no deal.II, so they run in every configuration.
add_executable(test_apps
  test_biaxial_run.cc
  test_local_strain.cc
  test_rev_study.cc
)
target_link_libraries(test_apps PRIVATE cosmic::dem_run cosmic::rev_study_driver cosmic::test_common
                      GTest::gtest_main cosmic::warnings)
gtest_discover_tests(test_apps TEST_PREFIX apps. DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# Whole-app tests (the executables read a .prm, so they need deal.II): bad input is refused
# with a message naming the entry and a non-zero exit; a tiny run finishes and restarts.
if(NOT COSMIC_WITH_DEALII)
  return()
endif()
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh)
set(work ${CMAKE_CURRENT_BINARY_DIR})

function(bad_prm name text status)
  file(WRITE ${work}/${name}.prm "${ARGN}\n")
  add_test(NAME app.dem_biaxial.refuses.${name}
           COMMAND ${expect} "${text}" ${status} $<TARGET_FILE:dem_biaxial> ${work}/${name}.prm
           WORKING_DIRECTORY ${work})
endfunction()

bad_prm(negative_stiffness "Contact/Normal stiffness" 1
        "subsection Contact\n set Normal stiffness = -1e8\nend")
bad_prm(zero_grains "Specimen/Number of grains" 1
        "subsection Specimen\n set Number of grains = 0\nend")
bad_prm(too_few_grains "Specimen/Number of grains" 1
        "subsection Specimen\n set Number of grains = 3\nend")
bad_prm(time_step_above_bound "Numerics/Time step" 1
        "subsection Numerics\n set Time step = 1e-4\nend")
bad_prm(low_stiffness_ratio "E / p" 1
        "subsection Contact\n set Normal stiffness = 1e7\nend")
bad_prm(disorder_out_of_range "Specimen/Disorder" 1
        "subsection Specimen\n set Disorder = 1.5\nend")
bad_prm(unknown_entry "No such entry" 1
        "subsection Specimen\n set No such entry = 3\nend")
bad_prm(not_a_number "Width" 1
        "subsection Specimen\n set Width = wide\nend")
bad_prm(duplicate_entry "Specimen/Number of grains': set twice, on lines 2 and 4" 1
        "subsection Specimen\n set Number of grains = 300\n set Width = 0.01\n set Number  of grains = 200\nend")
add_test(NAME app.dem_biaxial.refuses.missing_file
         COMMAND ${expect} "does not exist" 1 $<TARGET_FILE:dem_biaxial> ${work}/does_not_exist.prm)
add_test(NAME app.dem_biaxial.refuses.folder_as_parameter_file
         COMMAND ${expect} "is a folder" 1 $<TARGET_FILE:dem_biaxial> ${work})
add_test(NAME app.dem_biaxial.refuses.bad_option
         COMMAND ${expect} "--threads" 1 $<TARGET_FILE:dem_biaxial> --threads zero)

# A numerical blow-up stops the run with exit status 3, naming step and grain.
file(WRITE ${work}/blowup.prm "subsection Specimen\n set Number of grains = 60\n set Width = 0.006\nend\nsubsection Numerics\n set Maximum overlap ratio = 1e-5\nend\nsubsection Output\n set Directory = ${work}/out_blowup\nend\n")
add_test(NAME app.dem_biaxial.blow_up_is_reported
         COMMAND ${expect} "BLOW-UP" 3 $<TARGET_FILE:dem_biaxial> ${work}/blowup.prm --overwrite)

# A tiny complete run: exit 0 and the response table is there.
file(WRITE ${work}/tiny.prm "subsection Specimen\n set Number of grains = 60\n set Width = 0.006\nend\nsubsection Loading\n set Final axial strain = 0.003\n set Inertial number = 1e-3\nend\nsubsection Output\n set Directory = ${work}/out_tiny\n set Snapshot strain interval = 0.001\nend\n")
add_test(NAME app.dem_biaxial.tiny_run
         COMMAND $<TARGET_FILE:dem_biaxial> ${work}/tiny.prm --overwrite --threads 1)
set_tests_properties(app.dem_biaxial.tiny_run PROPERTIES
                     PASS_REGULAR_EXPRESSION "finished at step")

# SIGINT writes a checkpoint (exit 130) and --restart finishes the run.
file(WRITE ${work}/sigint.prm "subsection Specimen\n set Number of grains = 150\n set Width = 0.0098\nend\nsubsection Loading\n set Final axial strain = 0.03\n set Inertial number = 1e-3\nend\nsubsection Output\n set Directory = ${work}/out_sigint\n set Progress interval = 0.2\nend\n")
add_test(NAME app.dem_biaxial.sigint_checkpoint_restart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sigint_checkpoint.sh $<TARGET_FILE:dem_biaxial>
                 ${work}/sigint.prm ${work}/out_sigint)

# Two runs on one folder: the second is refused while the first lives; after kill -9 the
# stale lock is taken over and --restart continues.
file(WRITE ${work}/lock.prm "subsection Specimen\n set Number of grains = 150\n set Width = 0.0098\nend\nsubsection Loading\n set Final axial strain = 0.03\n set Inertial number = 1e-3\nend\nsubsection Output\n set Directory = ${work}/out_lock\n set Progress interval = 0.2\n set Checkpoint interval = 500\nend\n")
add_test(NAME app.dem_biaxial.fault.two_runs_one_folder_and_kill9_restart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/folder_lock.sh $<TARGET_FILE:dem_biaxial>
                 ${work}/lock.prm ${work}/out_lock)

# rev_study: bad input named, non-zero exit.
function(rev_bad_prm name text)
  file(WRITE ${work}/rev_${name}.prm "${ARGN}\n")
  add_test(NAME app.rev_study.refuses.${name}
           COMMAND ${expect} "${text}" 1 $<TARGET_FILE:rev_study> ${work}/rev_${name}.prm
           WORKING_DIRECTORY ${work})
endfunction()
rev_bad_prm(zero_size "Sizes" "subsection REV\n set Sizes = 5, 0\nend")
rev_bad_prm(drop_fraction "Band/Stress drop fraction"
            "subsection Band\n set Stress drop fraction = 2\nend")
rev_bad_prm(basis_count "REV/Number of basis particles"
            "subsection REV\n set Number of basis particles = 0\nend")
rev_bad_prm(missing_input "response.csv"
            "subsection Input\n set Directory = ${work}/no_such_run\nend\nsubsection Output\n set Directory = ${work}/rev_out_missing\nend")
add_test(NAME app.rev_study.refuses.bad_option
         COMMAND ${expect} "--threads" 1 $<TARGET_FILE:rev_study> --threads zero)

# The REV study on the tiny run (three sizes, so that every figure of rev_figures.py is drawn:
# tests/scripts).
set_tests_properties(app.dem_biaxial.tiny_run PROPERTIES FIXTURES_SETUP dem_tiny_run)
file(WRITE ${work}/tiny_rev.prm "subsection REV\n set Sizes = 3, 5, 7\n set Number of basis particles = 12\n set Wall margin = 1\nend\nsubsection Output\n set ParaView = false\nend\n")
add_test(NAME app.rev_study.tiny_run
         COMMAND $<TARGET_FILE:rev_study> ${work}/tiny_rev.prm --input ${work}/out_tiny
                 --output ${work}/out_tiny_rev --overwrite)
set_tests_properties(app.rev_study.tiny_run PROPERTIES FIXTURES_REQUIRED dem_tiny_run
                     FIXTURES_SETUP rev_tiny_run PASS_REGULAR_EXPRESSION "REV_7 mean_members")

# Implausible REV sizes are refused by name: twice the same, one wider than the specimen.
file(WRITE ${work}/rev_duplicate.prm "subsection REV\n set Sizes = 3, 5, 3\nend\n")
add_test(NAME app.rev_study.refuses.duplicate_size
         COMMAND ${expect} "size 3 is given twice" 1 $<TARGET_FILE:rev_study>
                 ${work}/rev_duplicate.prm --input ${work}/out_tiny --output ${work}/out_rev_dup)
file(WRITE ${work}/rev_too_large.prm "subsection REV\n set Sizes = 5, 40\nend\n")
add_test(NAME app.rev_study.refuses.size_beyond_the_specimen
         COMMAND ${expect} "REV_40 (diameter" 1 $<TARGET_FILE:rev_study>
                 ${work}/rev_too_large.prm --input ${work}/out_tiny --output ${work}/out_rev_big)
set_tests_properties(app.rev_study.refuses.duplicate_size
                     app.rev_study.refuses.size_beyond_the_specimen PROPERTIES
                     FIXTURES_REQUIRED dem_tiny_run)

# rev_study --overwrite with fewer sizes leaves no table of the earlier sizes.
file(WRITE ${work}/rev_35.prm "subsection REV\n set Sizes = 3, 5\n set Number of basis particles = 4\nend\nsubsection Output\n set ParaView = false\nend\n")
file(WRITE ${work}/rev_3.prm "subsection REV\n set Sizes = 3\n set Number of basis particles = 4\nend\nsubsection Output\n set ParaView = false\nend\n")
add_test(NAME app.rev_study.fault.overwrite_with_fewer_sizes
         COMMAND bash -c "rm -rf $1 && $0 ${work}/rev_35.prm --input ${work}/out_tiny --output $1 > /dev/null && test -f $1/rev_5.csv && $0 ${work}/rev_3.prm --input ${work}/out_tiny --output $1 --overwrite > /dev/null && test -f $1/rev_3.csv && ! test -e $1/rev_5.csv"
                 $<TARGET_FILE:rev_study> ${work}/out_rev_fewer)
set_tests_properties(app.rev_study.fault.overwrite_with_fewer_sizes PROPERTIES
                     FIXTURES_REQUIRED dem_tiny_run)

# The condensed REV tangent against finite differences on REVs cut from the tiny run.
add_test(NAME app.rev_tangent_check.tiny_run
         COMMAND $<TARGET_FILE:rev_tangent_check> --input ${work}/out_tiny --snapshot 3 --size 3
                 --count 2)
set_tests_properties(app.rev_tangent_check.tiny_run PROPERTIES FIXTURES_REQUIRED dem_tiny_run)

# The REVs of the tiny run in simple shear at constant p: the control holds -p, the shear
# stiffness is positive and the dense packing dilates (check_rev_shear.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME app.rev_shear_study.tiny_run
         COMMAND bash -c "$0 --input $1 --sizes 3 --count 4 --final 0.05 --increments 5 --threads 1 --output $2 && ${Python3_EXECUTABLE} $3 $2 1e-2"
                 $<TARGET_FILE:rev_shear_study> ${work}/out_tiny ${work}/tiny_shear.csv
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_rev_shear.py)
# The same REVs sheared as a DEM (--dynamic, coupling::RevFlow) under P and T: the servo holds
# the increments' mean stresses at -p (to 2 %: the first sheared increment, where the dilation
# sets in, lags by 1 %), the shear stiffness is positive, the packing dilates.
add_test(NAME app.rev_shear_study.dynamic_tiny_run
         COMMAND bash -c "$0 --input $1 --sizes 3 --constraints P,T --count 4 --final 0.05 --increments 5 --dynamic 2.5e-3 --threads 1 --output $2 && ${Python3_EXECUTABLE} $3 $2 2e-2"
                 $<TARGET_FILE:rev_shear_study> ${work}/out_tiny ${work}/tiny_shear_dynamic.csv
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_rev_shear.py)
# Periodic cells of the tiny run's grains (--periodic), consolidated to -p and sheared as a DEM:
# the same checks.
add_test(NAME app.rev_shear_study.periodic_tiny_run
         COMMAND bash -c "$0 --input $1 --periodic 6 --count 2 --final 0.05 --increments 5 --dynamic 2.5e-3 --threads 1 --output $2 && ${Python3_EXECUTABLE} $3 $2 2e-2"
                 $<TARGET_FILE:rev_shear_study> ${work}/out_tiny ${work}/tiny_shear_periodic.csv
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_rev_shear.py)
add_test(NAME app.rev_shear_study.refuses.periodic_without_dynamic
         COMMAND ${expect} "--periodic needs --dynamic" 1 $<TARGET_FILE:rev_shear_study> --periodic 8)
add_test(NAME app.rev_shear_study.refuses.dynamic_with_flow
         COMMAND ${expect} "exclude each other" 1 $<TARGET_FILE:rev_shear_study> --dynamic 1e-3 --flow 10)
add_test(NAME app.rev_shear_study.refuses.bad_inertial_number
         COMMAND ${expect} "--dynamic" 1 $<TARGET_FILE:rev_shear_study> --dynamic fast)
add_test(NAME app.rev_shear_study.refuses.bad_final
         COMMAND ${expect} "--final" 1 $<TARGET_FILE:rev_shear_study> --final 3)
# The neighbourhoods' strain of the tiny run (not localized at 0.3 %): their mean is the
# walls' strain (check_local_strain.py).
add_test(NAME app.dem_local_strain.tiny_run
         COMMAND bash -c "$0 --input $1 --size 3 --output $2.csv > $2.txt && ${Python3_EXECUTABLE} $3 $2.txt 0.2"
                 $<TARGET_FILE:dem_local_strain> ${work}/out_tiny ${work}/tiny_local_strain
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_local_strain.py)
add_test(NAME app.dem_local_strain.refuses.missing_run
         COMMAND ${expect} "no_such_run" 1 $<TARGET_FILE:dem_local_strain> --input ${work}/no_such_run)
# The REVs of the tiny run on the homogeneous biaxial path under D, P and T: compression
# stiffens, the held confinement lets them widen, D is the stiff bound (check_rev_constraints.py).
add_test(NAME app.rev_constraint_study.tiny_run
         COMMAND bash -c "$0 --input $1 --sizes 3 --constraints D,P,T --count 4 --final 0.002 --increments 4 --threads 1 --output $2 && ${Python3_EXECUTABLE} $3 $2"
                 $<TARGET_FILE:rev_constraint_study> ${work}/out_tiny ${work}/tiny_constraints.csv
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_rev_constraints.py)
add_test(NAME app.rev_constraint_study.refuses.bad_constraint
         COMMAND ${expect} "--constraints lists D, P and/or T" 1
                 $<TARGET_FILE:rev_constraint_study> --constraints P,X)
set_tests_properties(app.rev_shear_study.tiny_run app.rev_shear_study.dynamic_tiny_run
                     app.rev_shear_study.periodic_tiny_run
                     app.dem_local_strain.tiny_run
                     app.rev_constraint_study.tiny_run PROPERTIES FIXTURES_REQUIRED dem_tiny_run)
