# Tests in Debian's headless chromium, driven by selenium through chromedriver (browser.*): the
# report page's trajectory viewer and the videos of `ladder render`. They run the ladder of this
# build with its plugins and reports module (build `all` first), and report SKIPPED, with what is
# missing, where chromium, chromium-driver or python3-selenium is not installed (scripts/deps
# installs them).
set(LADDER_BROWSER_PYTHON /usr/bin/python3 CACHE FILEPATH
    "The Python with selenium that runs the browser.* tests (Debian's python3-selenium)")
foreach(name IN ITEMS viewer video)
  if(EXISTS ${LADDER_BROWSER_PYTHON})
    add_test(NAME browser.${name}
             COMMAND ${LADDER_BROWSER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  else()
    add_test(NAME browser.${name}
             COMMAND sh -c "echo 'SKIPPED: ${LADDER_BROWSER_PYTHON} does not exist'; exit 77")
  endif()
  set_tests_properties(browser.${name} PROPERTIES
    SKIP_RETURN_CODE 77
    ENVIRONMENT "LADDER_CLI=$<TARGET_FILE:ladder>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300
    LABELS browser)
endforeach()
