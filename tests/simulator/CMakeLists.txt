# Start-file readers and writers; built from the sources directly so that the tests do not
# wait for the rest of the simulator library.
foreach(t test_lammps_data test_extxyz)
  add_executable(${t} ${t}.cpp ${START_FILE_SOURCES})
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${t})
endforeach()

# Contact laws, engine, whole runs of the tiny scene, the observables against hand computation,
# the production force kernel against the reference kernel and across thread counts, and the
# record written with and without its own thread (test_async_record).
# Label "long": many whole runs each, a minute or more apiece under ASan + UBSan (about 25
# minutes together); the sanitizer run (README) leaves them out with -LE long. The engine,
# recorder and resume paths they use stay covered there by test_dry_run's whole runs and the
# LAMMPS parity runs.
set(LONG_RUN_TESTS test_run test_extreme test_kernel test_auto_dt test_laws test_event_windows)
foreach(t test_contact test_engine test_run test_lammps_parity test_extreme test_observables test_kernel test_pool test_auto_dt test_laws
          test_event_windows test_async_record)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE simcore GTest::gtest_main)
  set(props TIMEOUT 900)
  if(t IN_LIST LONG_RUN_TESTS)
    list(APPEND props LABELS long)
  endif()
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endforeach()
# test_kernel's bit-identity half (thread counts, instruction sets, Stribeck = Coulomb)
target_sources(test_kernel PRIVATE test_kernel_bits.cpp)

# A real crash (SIGKILL inside the shear stage) and resume, against an uninterrupted run.
add_test(NAME KillAndResume.ShearsimKilledAndResumedEqualsStraightRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_and_resume.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
# long: three runs of strain 0.3, past its 300 s timeout in a sanitizer build.
set_tests_properties(KillAndResume.ShearsimKilledAndResumedEqualsStraightRun PROPERTIES TIMEOUT 300 LABELS long)

# The committed demo record is what this build makes (data-samples/make.sh remakes it).
add_test(NAME DataSamples.DemoRecordIsWhatThisBuildMakes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sample_reproduces.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(DataSamples.DemoRecordIsWhatThisBuildMakes PROPERTIES TIMEOUT 300 LABELS long)

# A full disk under a checkpoint, a record and a catalog: exit code 3, one-line message, no
# signal, nothing half-written left, and a resume once there is space again (a tmpfs; skipped
# where none can be mounted).
add_test(NAME DiskFull.CheckpointRecordAndCatalogStopCleanlyAndResume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/disk_full.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(DiskFull.CheckpointRecordAndCatalogStopCleanlyAndResume PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                     LABELS long)

# shearsim --dry-run (run as a process too), old checkpoints' phi convention, and the
# end-of-run quasi-static counters.
add_executable(test_dry_run test_dry_run.cpp)
target_link_libraries(test_dry_run PRIVATE simcore GTest::gtest_main)
target_compile_definitions(test_dry_run PRIVATE SHEARSIM_BIN="$<TARGET_FILE:shearsim>")
add_dependencies(test_dry_run shearsim)
gtest_discover_tests(test_dry_run DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The kill campaign: 21 kills at the writer's named stages and 20 at random, with event
# windows, periodic snapshots and the asynchronous writer; every resume bit-identical to an
# uninterrupted run in the whole record and the final state (about 3 minutes).
add_test(NAME KillCampaign.EveryKilledRunResumesBitIdentical
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_campaign.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR} 20)
set_tests_properties(KillCampaign.EveryKilledRunResumesBitIdentical PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS long)

# The comparison helper sees a row more (h5diff -d 0 does not: "Some objects are not comparable").
add_test(NAME SameRecord.FailsOnARecordWithOneRowMore
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_record_sees_rows.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(SameRecord.FailsOnARecordWithOneRowMore PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# One writer per record: a second run and a resume of a live run refused naming the holder;
# a stale lock after a kill taken by the resume.
add_test(NAME OneWriter.SecondRunAndLiveResumeRefusedStaleLockTaken
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/one_writer.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(OneWriter.SecondRunAndLiveResumeRefusedStaleLockTaken PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

# quakes reading a record that shearsim is writing: no read fails on the file.
add_test(NAME LiveRead.QuakesReadsARecordBeingWritten
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_read.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(LiveRead.QuakesReadsARecordBeingWritten PROPERTIES TIMEOUT 300)

# ulimit -f under a record: exit 3 with one line, not SIGXFSZ; the resume gives the
# uninterrupted run's record.
add_test(NAME FileSizeLimit.StopsWithAFileErrorAndResumes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/file_size_limit.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(FileSizeLimit.StopsWithAFileErrorAndResumes PROPERTIES TIMEOUT 300)
