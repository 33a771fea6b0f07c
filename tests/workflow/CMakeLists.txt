# The sweep workflow (workflow/Snakefile) run for real on the tiny grid, killed and rerun.
add_test(NAME Workflow.TinyGridKilledAndRerunRedoesOnlyTheMissingWork
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_tiny_grid.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(Workflow.TinyGridKilledAndRerunRedoesOnlyTheMissingWork PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)

# The same grid through `snakemake --slurm` on a single-node Slurm cluster started for the test.
add_test(NAME Workflow.TinyGridThroughSnakemakeOnALocalSlurmCluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_tiny_grid_slurm.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(Workflow.TinyGridThroughSnakemakeOnALocalSlurmCluster PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK slurm)

# A campaign over sessions: committed products count as done on a fresh clone.
add_test(NAME Workflow.CampaignRerunsOnlyWhatIsNotCommitted
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_resume.sh $<TARGET_FILE_DIR:shearsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(Workflow.CampaignRerunsOnlyWhatIsNotCommitted PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
