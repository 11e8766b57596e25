# The docs' names (README.md, docs/*.md) against the tree and the boomsph binary:
# scripts/check_doc_names.py says which backticked names do not exist (its rules are in its
# header); its self-test renames a case key, a path and a function in a copy of the docs and
# checks that exactly those are reported. Included from CMakeLists.txt after enable_testing().
set(BOOMSPH_DOCS_PYTHON /usr/bin/python3)
add_test(NAME DocNames
         COMMAND ${BOOMSPH_DOCS_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_doc_names.py
                 $<TARGET_FILE:boomsph> --root ${CMAKE_SOURCE_DIR})
add_test(NAME DocNamesSelfTest
         COMMAND ${BOOMSPH_DOCS_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_doc_names.py
                 --self-test $<TARGET_FILE:boomsph> --root ${CMAKE_SOURCE_DIR})
set_tests_properties(DocNames DocNamesSelfTest PROPERTIES LABELS docs TIMEOUT 120)
# scripts/campaign.py (issue 29's campaign tables) on designed results: tests/test_campaign.py.
add_test(NAME CampaignTable
         COMMAND ${BOOMSPH_DOCS_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_campaign.py ${CMAKE_SOURCE_DIR}/scripts)
set_tests_properties(CampaignTable PROPERTIES LABELS docs TIMEOUT 60)
# scripts/paper_figures.py's choice of runs and instants on designed run folders: tests/test_paper_figures.py.
add_test(NAME PaperFiguresInstants
         COMMAND ${BOOMSPH_DOCS_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_paper_figures.py ${CMAKE_SOURCE_DIR}/scripts)
set_tests_properties(PaperFiguresInstants PROPERTIES LABELS docs TIMEOUT 60)
