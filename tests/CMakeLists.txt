include(GoogleTest)

if(CLUSTERLIGHT_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every MPI run (tests and CLI checks) gets these: Open MPI as root, more ranks than cores, and
# one llvmpipe thread per rank.
set(CLUSTERLIGHT_TEST_ENV
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    LP_NUM_THREADS=1)

# --- the tree's shape: folder layers without cycles, <mpi.h> only in mpi/, no GL in compositor/ -----
add_executable(layers tools/layers.cpp)
target_link_libraries(layers PRIVATE clusterlight_warnings)
add_test(NAME layers COMMAND layers ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES TIMEOUT 60 LABELS "quick")

# --- the compositor under SimGrid's SMPI (issue 20): 16 simulated ranks against the serial composite
add_test(NAME smpi.composite_16
         COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/simulated_composite.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(smpi.composite_16 PROPERTIES TIMEOUT 600 LABELS "mpi")

# --- unit tests: no GL, no MPI -------------------------------------------------------------------
add_executable(unit_tests
  unit/background_writer_test.cpp
  unit/camera_path_test.cpp
  unit/compositor_test.cpp
  unit/config_schema_test.cpp
  unit/config_test.cpp
  unit/image_test.cpp
  unit/kd_tree_test.cpp
  unit/mesh_import_test.cpp
  unit/procedural_test.cpp
  unit/resources_test.cpp
  unit/shader_source_test.cpp
  unit/tile_grid_test.cpp
  unit/volume_test.cpp)
target_link_libraries(unit_tests PRIVATE clusterlight_app GTest::gtest_main clusterlight_warnings)
target_compile_definitions(unit_tests PRIVATE CLUSTERLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS unit)
# All of them in one process, for the quick label (a discovered test takes one label here).
add_test(NAME unit.all COMMAND unit_tests)
set_tests_properties(unit.all PROPERTIES TIMEOUT 120 LABELS quick)

# --- GL tests: one process, one EGL context (llvmpipe on CI) --------------------------------------
add_executable(gl_tests
  gl/gl_main.cpp
  gl/egl_test.cpp
  gl/ao_test.cpp
  gl/gbuffer_test.cpp
  gl/loop_budget_test.cpp
  gl/post_test.cpp
  gl/scatter_test.cpp
  gl/shadow_test.cpp
  gl/shader_compile_test.cpp
  gl/volume_test.cpp)
target_link_libraries(gl_tests PRIVATE clusterlight_app GTest::gtest clusterlight_warnings)
target_compile_definitions(gl_tests PRIVATE CLUSTERLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The ambient claims trace an Embree reference of an 800×450 scene (about 15 s on two cores).
gtest_discover_tests(gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240 ENVIRONMENT "LP_NUM_THREADS=2")

# --- MPI tests: the same gtest binary under mpirun at several rank counts --------------------------
add_executable(mpi_tests
  mpi/mpi_main.cpp
  mpi/arrival_test.cpp
  mpi/block_interleave_test.cpp
  mpi/composite_test.cpp
  mpi/error_policy_test.cpp
  mpi/frame_memory_test.cpp
  mpi/gather_test.cpp
  mpi/frame_invariance_test.cpp
  mpi/forwarding_test.cpp)
target_link_libraries(mpi_tests PRIVATE clusterlight_app GTest::gtest Imath::Imath clusterlight_warnings)

function(clusterlight_mpi_test name ranks filter timeout)
  add_test(NAME ${name}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:mpi_tests> --gtest_filter=${filter} ${MPIEXEC_POSTFLAGS})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} PROCESSORS ${ranks} LABELS mpi
                                          ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")
endfunction()
foreach(n 1 2 3 4)
  clusterlight_mpi_test(mpi.error_policy.n${n} ${n} "ErrorPolicy.*:Communicator.*:Arrival.*" 60)
  clusterlight_mpi_test(mpi.gather.n${n} ${n} "Gather.*" 60)
  clusterlight_mpi_test(mpi.block_interleave.n${n} ${n} "BlockInterleave.*" 60)
  clusterlight_mpi_test(mpi.frame_memory.n${n} ${n} "SharedWindow.*:FrameMemory.*" 60)
endforeach()
foreach(n 1 2 3 4 5 7 8)
  clusterlight_mpi_test(mpi.composite.n${n} ${n} "Composite.*" 300)
endforeach()
# One launch on 4 ranks renders with sub-communicators of 1, 2, 3 and 4 ranks.
clusterlight_mpi_test(mpi.tile_invariance.n4 4 "TileInvariance.*" 300)
clusterlight_mpi_test(mpi.brick_invariance.n4 4 "BrickInvariance.*" 600)
clusterlight_mpi_test(mpi.volume_brick_invariance.n3 3 "VolumeBrickInvariance.*" 300)
# Brick mode's forwarding against tile mode: sub-communicators of 2–5 ranks in one launch, 8 in
# another (both oversubscribed on CI's 2 cores).
clusterlight_mpi_test(mpi.forwarding.n5 5
  "VolumeForwarding.MultipleScatteringMatchesTileMode:VolumeForwarding.CameraOnASplitPlaneLosesNoPath:VolumeForwarding.WhiteFurnaceIsOne:VolumeForwarding.PathsCrossThreeBricks:VolumeForwarding.VdbShellMatchesTileMode:VolumeForwarding.OwnerDepositsEqualSummedDeposits"
  900)
clusterlight_mpi_test(mpi.forwarding.n8 8 "VolumeForwarding.MultipleScatteringMatchesTileModeAtEightRanks" 600)
# These render through GL as well (scripts/sanitize runs them without leak checks).
set_tests_properties(mpi.tile_invariance.n4 mpi.brick_invariance.n4 mpi.volume_brick_invariance.n3
                     mpi.forwarding.n5 mpi.forwarding.n8 PROPERTIES LABELS "mpi;gl")

# --- the executable end to end: exit statuses, messages, files -------------------------------------
add_executable(exr_equal tools/exr_equal.cpp)
target_link_libraries(exr_equal PRIVATE OpenImageIO::OpenImageIO clusterlight_warnings)

add_executable(make_test_volumes tools/make_test_volumes.cpp)
target_link_libraries(make_test_volumes PRIVATE clusterlight_app OpenVDB::openvdb clusterlight_warnings)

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
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${PROJECT_SOURCE_DIR}/tests/cli/run_expect.cmake)
  math(EXPR timeout "${T_MAX_SECONDS} + 30")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} PROCESSORS ${T_RANKS}
                                          ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")
endfunction()

# The bad-input matrix (tests/robustness): exit 2 on every rank, one message, no output.
add_subdirectory(robustness)

# A rank that dies (SIGKILL) mid-render: the job ends within 10 s, non-zero, naming rank 1.
add_test(NAME cli.rank_dies.n2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/kill_rank.sh ${MPIEXEC_EXECUTABLE}
                 $<TARGET_FILE:clusterlight> ${CLI_OUT}/killed)
set_tests_properties(cli.rank_dies.n2 PROPERTIES TIMEOUT 120 PROCESSORS 2
                                                 ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")
# The same in brick mode, mid-round while paths are forwarded between the bricks.
add_test(NAME cli.rank_dies_forwarding.n2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/kill_rank.sh ${MPIEXEC_EXECUTABLE}
                 $<TARGET_FILE:clusterlight> ${CLI_OUT}/killed_bricks bricks)
set_tests_properties(cli.rank_dies_forwarding.n2 PROPERTIES TIMEOUT 120 PROCESSORS 2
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

# A volume longer than GL_MAX_3D_TEXTURE_SIZE (2 400 voxels along x): brick mode on 4 ranks holds
# it at full resolution (rank 0's slab 604 voxels along x, ghost layers included) and traces its
# multiple scattering across the slabs; tile mode must downsample it, with its warning.
clusterlight_cli_test(cli.long_volume_bricks.n4 RANKS 4 EXPECT_EXIT 0 MAX_SECONDS 120
  ARGS render ${CMAKE_CURRENT_SOURCE_DIR}/data/long_volume.toml --mode bricks
       -o ${CLI_OUT}/long_volume_bricks.exr --stats ${CLI_OUT}/long_volume_bricks.json
  EXPECT_STDERR "block [(]6[0-9][0-9]×37×37[)]"
  FILES ${CLI_OUT}/long_volume_bricks.exr ${CLI_OUT}/long_volume_bricks.json)
clusterlight_cli_test(cli.long_volume_tiles.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 60
  ARGS render ${CMAKE_CURRENT_SOURCE_DIR}/data/long_volume.toml --mode tiles
       -o ${CLI_OUT}/long_volume_tiles.exr
  EXPECT_STDERR "volume: downsampled by 2" FILES ${CLI_OUT}/long_volume_tiles.exr)

# The Embree reference end to end, rows split over 2 ranks.
clusterlight_cli_test(cli.reference_ao.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 120
  ARGS reference ao --set image.width=160 --set image.height=90 -o ${CLI_OUT}/reference.exr
  EXPECT_STDOUT "wrote .*reference.exr [(]160×90[)]: .* rays per pixel"
  FILES ${CLI_OUT}/reference.exr)

clusterlight_cli_test(cli.help RANKS 1 EXPECT_EXIT 0 ARGS render --help EXPECT_STDOUT "--set")
clusterlight_cli_test(cli.info.n2 RANKS 2 EXPECT_EXIT 0 ARGS info
  EXPECT_STDOUT "rank 0/2  local rank 0 .*GL vendor: .*version: 4\\.[5-9].*\n  limits: 2D textures [0-9]+, 3D textures [0-9]+, .*memory: .*\nrank 1/2  local rank 1 ")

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
# The EXR says how it was made: the resolved config, the rank count and the git revision.
add_test(NAME cli.render_default.metadata
         COMMAND sh -c "oiiotool --info -v '${CLI_OUT}/default_n3.exr' | grep -q 'clusterlight/ranks: \"3\"' && oiiotool --info -v '${CLI_OUT}/default_n3.exr' | grep -Eq 'clusterlight/revision: \"[0-9a-f]{12}' && oiiotool --info -v '${CLI_OUT}/default_n3.exr' | grep -q 'volume.*seed'")
set_tests_properties(cli.render_default.metadata PROPERTIES
                     FIXTURES_REQUIRED render_default_n3 TIMEOUT 30)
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
# Seven bricks of the default scene balanced by triangles and the cloud's box (mixed): two of them
# hold no part of the cloud (a 1×1×1 block each),
# which must render, not hang (the majorant cost model once drew chords through a point forever).
clusterlight_cli_test(cli.render_bricks_without_volume_parts.n7 RANKS 7 EXPECT_EXIT 0
  MAX_SECONDS 120
  ARGS render -v --mode bricks --set image.width=129 --set image.height=65 --set volume.samples=4
       --set render.brick_balance="mixed" -o ${CLI_OUT}/bricks_n7.exr
  EXPECT_STDERR "volume: 1 voxels in this rank's block .1×1×1."
  FILES ${CLI_OUT}/bricks_n7.exr ${CLI_OUT}/bricks_n7.png)
add_test(NAME cli.render_bricks.n4_reads_in_place
         COMMAND ${CMAKE_COMMAND} -DSTATS=${CLI_OUT}/bricks_n4.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/stats_in_place.cmake)
set_tests_properties(cli.render_bricks.n4_reads_in_place PROPERTIES
                     FIXTURES_REQUIRED render_bricks_n4 TIMEOUT 30)
add_test(NAME cli.render_bricks.4_vs_1_rank
         COMMAND exr_equal ${CLI_OUT}/surfaces_n1.exr ${CLI_OUT}/bricks_n4.exr)
set_tests_properties(cli.render_bricks.4_vs_1_rank PROPERTIES
                     FIXTURES_REQUIRED "render_surfaces_n1;render_bricks_n4" TIMEOUT 30)
# Sequences: one launch renders tests/data/sequence.toml's 5 frames (scene, shaders and volume
# loaded once); frame 2, at a keyframe, must equal a still from that keyframe's camera, in tile
# mode on 2 ranks and in brick mode on 3 — nothing of one frame leaks into the next. Tile mode
# writes each frame's files behind the next frame (sequence.write_behind = "on"), brick mode
# as it goes ("auto" is off on llvmpipe).
set(SEQ ${DATA}/sequence.toml)
set(KEY2 --set sequence.frames=1 --set sequence.path="orbit" --set camera.position=[1.5,2.0,6.5]
         --set camera.look_at=[0.25,1.0,0.0])
foreach(mode tiles bricks)
  if(mode STREQUAL "tiles")
    set(n 2)
    set(behind --set sequence.write_behind="on")
  else()
    set(n 3)
    set(behind)
  endif()
  set(frames)
  foreach(f 0000 0001 0002 0003 0004)
    list(APPEND frames ${CLI_OUT}/seq_${mode}.${f}.exr ${CLI_OUT}/seq_${mode}.${f}.png)
  endforeach()
  clusterlight_cli_test(cli.sequence_${mode}.n${n} RANKS ${n} EXPECT_EXIT 0 MAX_SECONDS 120
    ARGS render ${SEQ} --mode ${mode} ${behind} -o ${CLI_OUT}/seq_${mode}.exr
         --stats ${CLI_OUT}/seq_${mode}.json
    EXPECT_STDOUT "wrote .*seq_${mode}.0000.exr … .*seq_${mode}.0004.exr.*first ms +steady ms.*steady state: [0-9.]+ frames/s rendered"
    FILES ${frames} ${CLI_OUT}/seq_${mode}.json NO_FILES ${CLI_OUT}/seq_${mode}.exr)
  set_tests_properties(cli.sequence_${mode}.n${n} PROPERTIES FIXTURES_SETUP sequence_${mode})
  clusterlight_cli_test(cli.sequence_still_${mode}.n${n} RANKS ${n} EXPECT_EXIT 0 MAX_SECONDS 60
    ARGS render ${SEQ} --mode ${mode} ${KEY2} -o ${CLI_OUT}/still_${mode}.exr
    FILES ${CLI_OUT}/still_${mode}.exr)
  set_tests_properties(cli.sequence_still_${mode}.n${n} PROPERTIES FIXTURES_SETUP still_${mode})
  add_test(NAME cli.sequence_${mode}.frame_2_is_the_still
           COMMAND exr_equal ${CLI_OUT}/seq_${mode}.0002.exr ${CLI_OUT}/still_${mode}.exr)
  set_tests_properties(cli.sequence_${mode}.frame_2_is_the_still PROPERTIES
                       FIXTURES_REQUIRED "sequence_${mode};still_${mode}" TIMEOUT 30)
endforeach()
# The stats split the first frame from the steady state, per pass.
add_test(NAME cli.sequence_tiles.stats
         COMMAND sh -c "grep -q '\"steady_state\"' '${CLI_OUT}/seq_tiles.json' && grep -q '\"frames_per_second\"' '${CLI_OUT}/seq_tiles.json' && grep -q '\"per_frame_passes_ms\"' '${CLI_OUT}/seq_tiles.json'")
set_tests_properties(cli.sequence_tiles.stats PROPERTIES FIXTURES_REQUIRED sequence_tiles TIMEOUT 30)
# A volume longer than GL_MAX_3D_TEXTURE_SIZE voxels (llvmpipe: 2048) is downsampled, with a
# warning, and renders.
clusterlight_cli_test(cli.volume_downsampled.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 60
  ARGS render ${SEQ} --set sequence.frames=1 --set sequence.path="orbit" --set volume.type="box"
       --set volume.min=[-12.0,1.0,-0.05] --set volume.max=[12.0,1.1,0.05]
       --set volume.voxel_size=0.01 -o ${CLI_OUT}/downsampled.exr
  EXPECT_STDERR "volume: downsampled by 2 to voxel size 0.02" FILES ${CLI_OUT}/downsampled.exr)
clusterlight_cli_test(cli.render_mesh.n2 RANKS 2 EXPECT_EXIT 0 MAX_SECONDS 60
  ARGS render ${DATA}/small_mesh.toml -o ${CLI_OUT}/mesh.exr
  FILES ${CLI_OUT}/mesh.exr ${CLI_OUT}/mesh.png)

# The edit loop's label (scripts/test -L quick, under 2 minutes on 2 cores): the layers, the unit
# tests (labelled where they are discovered), and a few MPI and end-to-end checks.
set_property(TEST mpi.composite.n2 mpi.gather.n2 mpi.error_policy.n2 mpi.frame_memory.n2
                  mpi.block_interleave.n2 cli.help cli.render_mesh.n2 APPEND PROPERTY LABELS quick)

# --- randomized invariance of the decompositions (tests/stress/stress.cpp): cases drawn from a
# printed seed, each rendered by the executable in tile mode and in brick mode on 2–9 ranks.
# scripts/stress runs the same for longer.
add_executable(stress stress/stress.cpp)
target_link_libraries(stress PRIVATE clusterlight_app OpenImageIO::OpenImageIO
                                     nlohmann_json::nlohmann_json clusterlight_warnings)
add_test(NAME stress
         COMMAND stress --exe $<TARGET_FILE:clusterlight> --mpirun ${MPIEXEC_EXECUTABLE} --cases 10)
set_tests_properties(stress PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS "stress"
                                       ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")

# --- Slurm: scripts/slurm/render.sbatch on a single-node Slurm the test starts itself (slurmctld,
# slurmd and munged of its own on loopback): sbatch --wait against mpirun bit for bit, and scancel
# mid-render leaving no rank and no file.
add_test(NAME slurm.render
         COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:clusterlight> $<TARGET_FILE:exr_equal>)
set_tests_properties(slurm.render PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS "slurm"
                                             SKIP_RETURN_CODE 77 ENVIRONMENT "${CLUSTERLIGHT_TEST_ENV}")
