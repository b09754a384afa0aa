include(GoogleTest)

# Every MPI run (tests and CLI checks) gets these: Open MPI as root, more ranks than cores, and
# one llvmpipe thread per rank.
set(CLUSTERLIGHT_TEST_ENV
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    LP_NUM_THREADS=1)

# --- unit tests: no GL, no MPI -------------------------------------------------------------------
add_executable(unit_tests
  unit/compositor_test.cpp
  unit/config_test.cpp
  unit/image_test.cpp
  unit/kd_tree_test.cpp
  unit/mesh_import_test.cpp
  unit/procedural_test.cpp
  unit/shader_source_test.cpp
  unit/tile_grid_test.cpp
  unit/volume_test.cpp)
target_link_libraries(unit_tests PRIVATE clusterlight_node GTest::gtest_main clusterlight_warnings)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# --- GL tests: one process, one EGL context (llvmpipe on CI) --------------------------------------
add_executable(gl_tests
  gl/gl_main.cpp
  gl/egl_test.cpp
  gl/ao_test.cpp
  gl/gbuffer_test.cpp
  gl/post_test.cpp
  gl/scatter_test.cpp
  gl/shadow_test.cpp
  gl/shader_compile_test.cpp
  gl/volume_test.cpp)
target_link_libraries(gl_tests PRIVATE clusterlight_node GTest::gtest clusterlight_warnings)
target_compile_definitions(gl_tests PRIVATE CLUSTERLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The ambient claims trace an Embree reference of an 800×450 scene (about 15 s on two cores).
gtest_discover_tests(gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240 ENVIRONMENT "LP_NUM_THREADS=2")

# --- MPI tests: the same gtest binary under mpirun at several rank counts --------------------------
add_executable(mpi_tests
  mpi/mpi_main.cpp
  mpi/composite_test.cpp
  mpi/error_policy_test.cpp
  mpi/gather_test.cpp
  mpi/frame_invariance_test.cpp)
target_link_libraries(mpi_tests PRIVATE clusterlight_node GTest::gtest Imath::Imath clusterlight_warnings)

function(clusterlight_mpi_test name ranks filter timeout)
  add_test(NAME ${name}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:mpi_tests> --gtest_filter=${filter} ${MPIEXEC_POSTFLAGS})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} PROCESSORS ${ranks}
                                          ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")
endfunction()
foreach(n 1 2 3 4)
  clusterlight_mpi_test(mpi.error_policy.n${n} ${n} "ErrorPolicy.*" 60)
  clusterlight_mpi_test(mpi.gather.n${n} ${n} "Gather.*" 60)
endforeach()
foreach(n 1 2 3 4 5 7 8)
  clusterlight_mpi_test(mpi.composite.n${n} ${n} "Composite.*" 300)
endforeach()
# One launch on 4 ranks renders with sub-communicators of 1, 2, 3 and 4 ranks.
clusterlight_mpi_test(mpi.tile_invariance.n4 4 "TileInvariance.*" 300)
clusterlight_mpi_test(mpi.brick_invariance.n4 4 "BrickInvariance.*" 600)
clusterlight_mpi_test(mpi.volume_brick_invariance.n3 3 "VolumeBrickInvariance.*" 300)

# --- the executable end to end: exit statuses, messages, files -------------------------------------
add_executable(exr_equal tools/exr_equal.cpp)
target_link_libraries(exr_equal PRIVATE OpenImageIO::OpenImageIO clusterlight_warnings)

add_executable(make_test_volumes tools/make_test_volumes.cpp)
target_link_libraries(make_test_volumes PRIVATE clusterlight_node OpenVDB::openvdb clusterlight_warnings)

set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${CLI_OUT})
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(EXE $<TARGET_FILE:clusterlight>)

# clusterlight_cli_test(NAME RANKS <n> EXPECT_EXIT <code> ARGS ... [EXPECT_STDERR re] [ONCE]
#                       [EXPECT_STDOUT re] [NO_FILES ...] [FILES ...] [MAX_SECONDS s])
function(clusterlight_cli_test name)
  cmake_parse_arguments(T "ONCE" "RANKS;EXPECT_EXIT;EXPECT_STDERR;EXPECT_STDOUT;MAX_SECONDS"
                        "ARGS;NO_FILES;FILES" ${ARGN})
  if(NOT T_MAX_SECONDS)
    set(T_MAX_SECONDS 60)
  endif()
  set(cmd ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${T_RANKS} ${EXE} ${T_ARGS})
  string(REPLACE ";" "|" cmd "${cmd}")
  string(REPLACE ";" "|" no_files "${T_NO_FILES}")
  string(REPLACE ";" "|" files "${T_FILES}")
  set(defs -DCOMMAND=${cmd} -DEXPECT_EXIT=${T_EXPECT_EXIT} -DMAX_SECONDS=${T_MAX_SECONDS}
           -DNO_FILES=${no_files} -DFILES=${files})
  if(DEFINED T_EXPECT_STDERR)
    list(APPEND defs -DEXPECT_STDERR=${T_EXPECT_STDERR})
  endif()
  if(DEFINED T_EXPECT_STDOUT)
    list(APPEND defs -DEXPECT_STDOUT=${T_EXPECT_STDOUT})
  endif()
  if(T_ONCE)
    list(APPEND defs -DONCE=1)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_expect.cmake)
  math(EXPR timeout "${T_MAX_SECONDS} + 30")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} PROCESSORS ${T_RANKS}
                                          ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")
endfunction()

# Bad input: exit 2 on every rank within a few seconds, one message naming file/line/key, no
# output left behind — at 1 and 2 ranks.
foreach(n 1 2)
  set(out ${CLI_OUT}/bad_n${n}.exr)
  set(pngout ${CLI_OUT}/bad_n${n}.png)
  clusterlight_cli_test(cli.bad_option.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --frobnicate -o ${out} EXPECT_STDERR "command line: .*frobnicate" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.no_subcommand.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    EXPECT_STDERR "command line: " ONCE)
  clusterlight_cli_test(cli.bad_set_value.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set image.width=0 -o ${out}
    EXPECT_STDERR "image.width: 0 is out of range \\[1, 16384\\]" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_set_syntax.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set image.width -o ${out} EXPECT_STDERR "--set image.width: expected key=value"
    ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.missing_config.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${DATA}/no_such.toml -o ${out} EXPECT_STDERR "no_such.toml: config file not found"
    ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.unknown_key.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${DATA}/unknown_key.toml -o ${out}
    EXPECT_STDERR "unknown_key.toml:5:1: image.fov: unknown key" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.missing_mesh.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${DATA}/missing_mesh.toml -o ${out}
    EXPECT_STDERR "missing_mesh.toml:2:1: object\\[0\\].file: .*no_such_mesh.obj: mesh file not found"
    ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.missing_output_folder.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render -o ${CLI_OUT}/no_such_folder/x.exr EXPECT_STDERR "output folder .* does not exist"
    ONCE NO_FILES ${CLI_OUT}/no_such_folder/x.exr)
  clusterlight_cli_test(cli.missing_stats_folder.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render -o ${out} --stats ${CLI_OUT}/no_such_folder/s.json
    EXPECT_STDERR "stats folder .* does not exist" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.not_exr.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render -o ${CLI_OUT}/x.tif EXPECT_STDERR "must be an .exr file" ONCE NO_FILES ${CLI_OUT}/x.tif)
  clusterlight_cli_test(cli.bad_mode.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --mode slices -o ${out} EXPECT_STDERR "render.mode: 'slices' is not one of 'tiles', 'bricks'"
    ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_radix_factors.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 20
    ARGS render --mode bricks --strategy radix-k --set compositor.radix_factors=[3] -o ${out}
    EXPECT_STDERR "radix_factors: the factors multiply to 3, not the rank count ${n}" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_ao_radius.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set ao.radius=0 -o ${out} EXPECT_STDERR "ao.radius: 0 is out of range [(]0, 10000" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_ao_samples.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set ao.samples=0 -o ${out} EXPECT_STDERR "ao.samples: 0 is out of range \\[1, 256]" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_ao_method.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set ao.method="ssao" -o ${out} EXPECT_STDERR "ao.method: 'ssao' is not one of"
    ONCE NO_FILES ${out} ${pngout})
  # Volumes: each message names the file and the grid, on every rank.
  set(vdb ${CLI_OUT}/volumes)
  foreach(case "missing|${vdb}/no_such.vdb|density|no_such.vdb: volume file not found"
                "no_grid|${vdb}/cloud.vdb|smoke|cloud.vdb: no grid named 'smoke'"
                "wrong_type|${vdb}/vector.vdb|density|vector.vdb: grid 'density' is vec3s, not float"
                "nan|${vdb}/nan.vdb|density|nan.vdb: grid 'density' has density nan at voxel [(]3, 4, 5[)]"
                "negative|${vdb}/negative.vdb|density|negative.vdb: grid 'density' has density -0.5")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 label)
    list(GET parts 1 file)
    list(GET parts 2 grid)
    list(GET parts 3 message)
    clusterlight_cli_test(cli.bad_volume_${label}.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 20
      ARGS render --set volume.type="file" --set volume.file="${file}" --set volume.grid="${grid}"
           -o ${out}
      EXPECT_STDERR "${message}" NO_FILES ${out} ${pngout})
    set_tests_properties(cli.bad_volume_${label}.n${n} PROPERTIES FIXTURES_REQUIRED test_volumes)
  endforeach()
  clusterlight_cli_test(cli.bad_volume_sampler.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set volume.sampler="delta" -o ${out}
    EXPECT_STDERR "volume.sampler: 'delta' is not one of" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_volume_albedo.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set volume.albedo=1.5 -o ${out}
    EXPECT_STDERR "volume.albedo: 1.5 is out of range" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.reference_bad_config.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS reference ao --set ao.radius=-1 -o ${CLI_OUT}/ref_bad.exr EXPECT_STDERR "ao.radius: -1 is out of range" ONCE
    NO_FILES ${CLI_OUT}/ref_bad.exr)
endforeach()

# A rank that dies (SIGKILL) mid-render: the job ends within 10 s, non-zero, naming rank 1.
add_test(NAME cli.rank_dies.n2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/kill_rank.sh ${MPIEXEC_EXECUTABLE}
                 $<TARGET_FILE:clusterlight> ${CLI_OUT}/killed)
set_tests_properties(cli.rank_dies.n2 PROPERTIES TIMEOUT 120 PROCESSORS 2
                                                 ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")

# The test volumes (good and bad OpenVDB files) for the CLI tests.
add_test(NAME cli.make_test_volumes COMMAND make_test_volumes ${CLI_OUT}/volumes)
set_tests_properties(cli.make_test_volumes PROPERTIES FIXTURES_SETUP test_volumes TIMEOUT 60)
# A volume from a file, rendered on 2 ranks in tile and brick mode.
foreach(mode tiles bricks)
  clusterlight_cli_test(cli.render_vdb_${mode}.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 60
    ARGS render --mode ${mode} --set image.width=160 --set image.height=90
         --set volume.type="file" --set volume.file="${CLI_OUT}/volumes/cloud.vdb"
         -o ${CLI_OUT}/vdb_${mode}.exr --stats ${CLI_OUT}/vdb_${mode}.json
    EXPECT_STDOUT "wrote .*vdb_${mode}.exr" FILES ${CLI_OUT}/vdb_${mode}.exr)
  set_tests_properties(cli.render_vdb_${mode}.n2 PROPERTIES FIXTURES_REQUIRED test_volumes)
endforeach()

# The Embree reference end to end, rows split over 2 ranks.
clusterlight_cli_test(cli.reference_ao.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 120
  ARGS reference ao --set image.width=160 --set image.height=90 -o ${CLI_OUT}/reference.exr
  EXPECT_STDOUT "wrote .*reference.exr [(]160×90[)]: .* rays per pixel"
  FILES ${CLI_OUT}/reference.exr)

clusterlight_cli_test(cli.help RANKS 1 EXPECT_EXIT 0 ARGS render --help EXPECT_STDOUT "--set")
clusterlight_cli_test(cli.info.n2 RANKS 2 EXPECT_EXIT 0 ARGS info
  EXPECT_STDOUT "rank 0/2  local rank 0 .*GL vendor: .*version: 4\\.[5-9].*\nrank 1/2  local rank 1 ")

# Rendering end to end: the default scene at 203×157 on 1 and 3 ranks gives identical files, and
# a scene with an imported mesh renders on 2 ranks.
foreach(n 1 3)
  clusterlight_cli_test(cli.render_default.n${n} RANKS ${n} EXPECT_EXIT 0 MAX_SECONDS 120
    ARGS render --set image.width=203 --set image.height=157 -o ${CLI_OUT}/default_n${n}.exr
         --stats ${CLI_OUT}/default_n${n}.json
    EXPECT_STDOUT "wrote .*default_n${n}.exr"
    FILES ${CLI_OUT}/default_n${n}.exr ${CLI_OUT}/default_n${n}.png ${CLI_OUT}/default_n${n}.json)
  set_tests_properties(cli.render_default.n${n} PROPERTIES FIXTURES_SETUP render_default_n${n})
endforeach()
add_test(NAME cli.render_default.1_vs_3_ranks
         COMMAND exr_equal ${CLI_OUT}/default_n1.exr ${CLI_OUT}/default_n3.exr)
set_tests_properties(cli.render_default.1_vs_3_ranks PROPERTIES
                     FIXTURES_REQUIRED "render_default_n1;render_default_n3" TIMEOUT 30)
# Brick mode through the CLI: 4 ranks with binary swap give the 1-rank tile image of the surfaces
# (the volume in brick mode is single scattering, its own test: mpi.volume_brick_invariance).
clusterlight_cli_test(cli.render_surfaces.n1 RANKS 1 EXPECT_EXIT 0 MAX_SECONDS 120
  ARGS render --set volume.type="none" --set image.width=203 --set image.height=157
       -o ${CLI_OUT}/surfaces_n1.exr
  EXPECT_STDOUT "wrote .*surfaces_n1.exr" FILES ${CLI_OUT}/surfaces_n1.exr)
set_tests_properties(cli.render_surfaces.n1 PROPERTIES FIXTURES_SETUP render_surfaces_n1)
clusterlight_cli_test(cli.render_bricks.n4 RANKS 4 EXPECT_EXIT 0 MAX_SECONDS 120
  ARGS render --mode bricks --strategy binary-swap --set volume.type="none"
       --set image.width=203 --set image.height=157
       -o ${CLI_OUT}/bricks_n4.exr --stats ${CLI_OUT}/bricks_n4.json
  EXPECT_STDOUT "bricks mode" FILES ${CLI_OUT}/bricks_n4.exr ${CLI_OUT}/bricks_n4.json)
set_tests_properties(cli.render_bricks.n4 PROPERTIES FIXTURES_SETUP render_bricks_n4)
add_test(NAME cli.render_bricks.4_vs_1_rank
         COMMAND exr_equal ${CLI_OUT}/surfaces_n1.exr ${CLI_OUT}/bricks_n4.exr)
set_tests_properties(cli.render_bricks.4_vs_1_rank PROPERTIES
                     FIXTURES_REQUIRED "render_surfaces_n1;render_bricks_n4" TIMEOUT 30)
clusterlight_cli_test(cli.render_mesh.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 60
  ARGS render ${DATA}/small_mesh.toml -o ${CLI_OUT}/mesh.exr
  FILES ${CLI_OUT}/mesh.exr ${CLI_OUT}/mesh.png)
