# The bad-input matrix: every case at 1 and 2 ranks must end with exit status 2 within 10 s (every
# rank gone: mpirun returns only then), one message naming the file, line and key or the path
# (ONCE: reported once, not per rank), and no output file left behind. The cases: the command
# line, the config (syntax, unknown keys, types, ranges, non-finite values, image sizes, required
# keys, key paths), resources (image and shadow map beyond the GL's limits, a frame beyond the
# node's memory), sequences (frame count, keyframes), meshes (missing, unreadable, empty,
# degenerate, non-finite), volumes (missing, no grid, wrong type, NaN or negative densities, bad
# box, non-finite settings) and the output (missing, unwritable or not an .exr). The files they read are beside this list and in ../data.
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
    EXPECT_STDERR "image.width: 0 is out of range \\[1, 32768\\]" ONCE NO_FILES ${out} ${pngout})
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
  clusterlight_cli_test(cli.bad_radix_factors.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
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
    clusterlight_cli_test(cli.bad_volume_${label}.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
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
  # --- added with the matrix: config syntax, types, ranges, required keys ---
  set(R ${CMAKE_CURRENT_SOURCE_DIR})
  clusterlight_cli_test(cli.bad_syntax.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${R}/syntax_error.toml -o ${out}
    EXPECT_STDERR "syntax_error.toml:3:8: TOML syntax error" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_type.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set image.width="wide" -o ${out}
    EXPECT_STDERR "image.width: expected an integer, got a string" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_non_finite.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set camera.fov_y=nan -o ${out}
    EXPECT_STDERR "camera.fov_y: expected a finite number, got nan" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_huge_image.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set image.height=100000 -o ${out}
    EXPECT_STDERR "image.height: 100000 is out of range \\[1, 32768\\]" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_shadow_map.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set sun.shadow_map_size=3 -o ${out}
    EXPECT_STDERR "sun.shadow_map_size: 3 is out of range" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_vector_element.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set object[0].albedo=[2,0,0] -o ${out}
    EXPECT_STDERR "object\\[0\\].albedo: element 0 = 2 is out of range" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_strategy.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set compositor.strategy="tree" -o ${out}
    EXPECT_STDERR "compositor.strategy: 'tree' is not one of" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_fog_g.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set fog.g=1 -o ${out} EXPECT_STDERR "fog.g: 1 is out of range" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.missing_object_type.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${R}/object_without_type.toml -o ${out}
    EXPECT_STDERR "object_without_type.toml:2:1: object\\[0\\].type: missing required key" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.missing_mesh_file_key.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${R}/mesh_without_file.toml -o ${out}
    EXPECT_STDERR "mesh_without_file.toml:2:1: object\\[0\\].file: missing required key" ONCE
    NO_FILES ${out} ${pngout})
  # --- meshes ---
  foreach(case "unreadable|unreadable.dat: cannot read mesh: No suitable reader"
               "empty|empty.obj: cannot read mesh"
               "degenerate|degenerate.obj: the file contains no [(]non-degenerate[)] triangles"
               "non_finite|non_finite.obj: vertex 3 of mesh 0 is not finite")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 label)
    list(GET parts 1 message)
    clusterlight_cli_test(cli.bad_mesh_${label}.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
      ARGS render ${R}/mesh_${label}.toml -o ${out}
      EXPECT_STDERR "mesh_${label}.toml:2:1: object\\[0\\].file: .*${message}" ONCE
      NO_FILES ${out} ${pngout})
  endforeach()
  # --- volumes beyond the files ---
  clusterlight_cli_test(cli.bad_volume_box.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set volume.max=[1,-5,1] -o ${out}
    EXPECT_STDERR "volume.max: must exceed volume.min on every axis" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_volume_density.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set volume.density=inf -o ${out}
    EXPECT_STDERR "volume.density: expected a finite number, got inf" ONCE NO_FILES ${out} ${pngout})
  # --- output ---
  clusterlight_cli_test(cli.unwritable_output_folder.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render -o /proc/clusterlight.exr
    EXPECT_STDERR "/proc/clusterlight.exr: cannot create files in the output folder '/proc'" ONCE
    NO_FILES /proc/clusterlight.exr)
  file(MAKE_DIRECTORY ${CLI_OUT}/a_folder.exr)
  clusterlight_cli_test(cli.output_is_a_folder.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render -o ${CLI_OUT}/a_folder.exr EXPECT_STDERR "a_folder.exr: is a folder" ONCE
    NO_FILES ${CLI_OUT}/a_folder.png)
  # --- resources, checked before anything large is allocated ---
  clusterlight_cli_test(cli.image_beyond_gl_limit.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set image.width=20000 --set image.height=100 -o ${out}
    EXPECT_STDERR "image.width: 20000 exceeds what .* can render" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.shadow_map_beyond_gl_limit.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set sun.shadow_map_size=30000 -o ${out}
    EXPECT_STDERR "sun.shadow_map_size: 30000 exceeds what .* can render" ONCE
    NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.image_beyond_memory.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set image.width=16384 --set image.height=16384 -o ${out}
    EXPECT_STDERR "image.width × image.height = 16384×16384.*: the ${n} rank.* on this node need at least [0-9.]+ GiB of host memory.*, more than the [0-9.]+ GiB available"
    ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_key_index.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set object[99999999999999999999].radius=1 -o ${out}
    EXPECT_STDERR "invalid key path" ONCE NO_FILES ${out} ${pngout})
  # --- sequences ---
  clusterlight_cli_test(cli.bad_frame_count.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set sequence.frames=0 -o ${out}
    EXPECT_STDERR "sequence.frames: 0 is out of range" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.bad_write_behind.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set sequence.frames=2 --set sequence.write_behind="sometimes" -o ${out}
    EXPECT_STDERR "sequence.write_behind: 'sometimes' is not one of 'auto', 'on', 'off'" ONCE
    NO_FILES ${out} ${pngout} ${CLI_OUT}/bad_n${n}.0000.exr)
  clusterlight_cli_test(cli.keyframes_missing.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render --set sequence.frames=3 --set sequence.path="keyframes" -o ${out}
    EXPECT_STDERR "sequence.keyframe: path .keyframes. needs" ONCE NO_FILES ${out} ${pngout})
  clusterlight_cli_test(cli.keyframes_not_increasing.n${n} RANKS ${n} EXPECT_EXIT 2 MAX_SECONDS 10
    ARGS render ${CMAKE_CURRENT_SOURCE_DIR}/keyframes_not_increasing.toml -o ${out}
    EXPECT_STDERR "keyframes_not_increasing.toml:15:9: sequence.keyframe.1..frame: must be greater"
    ONCE NO_FILES ${out} ${pngout} ${CLI_OUT}/bad_n${n}.0000.exr)
endforeach()

# A torus (the cost model's, compositor.torus) that does not hold the ranks.
clusterlight_cli_test(cli.bad_torus.n2 RANKS 2 EXPECT_EXIT 2 MAX_SECONDS 10
  ARGS render --mode bricks --set compositor.torus=[1] -o ${CLI_OUT}/bad_torus.exr
  EXPECT_STDERR "compositor.torus: 1 nodes × 1 ranks a node .* fewer than the 2 ranks" ONCE
  NO_FILES ${CLI_OUT}/bad_torus.exr ${CLI_OUT}/bad_torus.png)
set_property(TEST cli.bad_mode.n2 cli.bad_strategy.n2 APPEND PROPERTY LABELS quick)
