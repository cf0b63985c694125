# The regression tier: small runs diffed against tests/regression/known_good.json
# (DEM: final state bit for bit on 1 and 2 threads, 2D and 3D; CFD: a comparison's
# numbers to the sixth digit). `regression.py DIEFILL SOURCE --update` keeps new results.
add_test(NAME regression.dem
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression.py $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR}
                 --case dem-2d --case dem-3d)
set_tests_properties(regression.dem PROPERTIES LABELS "regression" TIMEOUT 300)
add_test(NAME regression.cfd
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression.py $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR}
                 --case cfd-interfoam)
set_tests_properties(regression.cfd PROPERTIES COST 45 LABELS "regression;openfoam" TIMEOUT 600 SKIP_RETURN_CODE 77)
