# netsketch-track: video -> dlib 68-point track (see main.cpp). Included from tools/CMakeLists.txt
# only when dlib and OpenCV were found.
set(NETSKETCH_DLIB_PREDICTOR "/usr/share/dlib/shape_predictor_68_face_landmarks.dat" CACHE FILEPATH
    "netsketch-track's default dlib 68-point shape predictor (Debian package libdlib-data)")

add_executable(netsketch-track main.cpp face_tracker.cpp)
# Imported targets: their headers are SYSTEM includes, so dlib's and OpenCV's own warnings stay
# out of netsketch_warnings (and -Werror).
target_link_libraries(netsketch-track PRIVATE netsketch::netsketch dlib::dlib
                                              opencv_core opencv_imgproc opencv_videoio)
target_compile_definitions(netsketch-track PRIVATE
  NETSKETCH_DLIB_PREDICTOR="${NETSKETCH_DLIB_PREDICTOR}")
netsketch_warnings(netsketch-track)
# dlib's detector and predictor are header templates, so a sanitizer build (scripts/test.sh
# --sanitize) would instrument them too and track at 0.3 frames/s instead of ~8. They are
# third-party code like the prebuilt libdlib and libopencv, which are not instrumented either:
# face_tracker.cpp is compiled without sanitizers, our own main.cpp keeps them.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(face_tracker.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=all)
endif()

if(NETSKETCH_BUILD_TESTS)
  # The first 20 frames of a shipped video, tracked and compared with the shipped track: the
  # same frames and the same landmarks (dlib's points are integers; see check_track.cmake).
  add_test(NAME tool_track_pyfeat
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:netsketch-track>
            -DDATA=${NETSKETCH_DATA_DIR} -DVIDEO_DATA=${NETSKETCH_REFERENCE_DATA_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/track_out -DPREDICTOR=${NETSKETCH_DLIB_PREDICTOR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_track.cmake)
  # The videos are not in the repository: without ../shared the test says it is skipped.
  set_tests_properties(tool_track_pyfeat PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # Live: the same 20 frames sent with --osf to a receiver written from OpenSeeFace's layout,
  # and the refusals of --camera and --osf (check_track_osf.py).
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME tool_track_osf
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_track_osf.py $<TARGET_FILE:netsketch-track>
              ${NETSKETCH_DATA_DIR} ${NETSKETCH_REFERENCE_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/track_osf_out)
    set_tests_properties(tool_track_osf PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
    # The camera path without a camera: --camera-replay plays the videos as a camera delivers
    # frames (real time, newest frame, numbered by read time, a track written on SIGINT).
    add_test(NAME tool_track_camera
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_track_camera.py $<TARGET_FILE:netsketch-track>
              ${NETSKETCH_DATA_DIR} ${NETSKETCH_REFERENCE_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/track_camera_out)
    # RUN_SERIAL: its frame numbers come from wall time, so a neighbour's load shows in them.
    set_tests_properties(tool_track_camera PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" RUN_SERIAL ON)
  endif()
endif()
