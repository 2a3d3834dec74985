# scan_ingest -> ego_align as two real processes on the mini dataset (loopback, domain 17).
if(TARGET scan_ingest AND TARGET ego_align)
  pls4d_add_test(ingest_align_test LABEL realdata
    SOURCES ingest_align_test.cpp
    LIBS pls4d::transport pls4d::kitti)
  add_dependencies(ingest_align_test scan_ingest ego_align)
endif()
