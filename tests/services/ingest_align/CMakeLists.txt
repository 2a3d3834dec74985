# scan_ingest -> ego_align as two real processes on the mini dataset (loopback, domain 17), read as
# the sampler reads them (points and pose joined).
if(TARGET scan_ingest AND TARGET ego_align)
  pls4d_add_test(ingest_align_test LABEL realdata
    SOURCES ingest_align_test.cpp
    LIBS pls4d::transport pls4d::kitti pls4d::stage_messages)
  add_dependencies(ingest_align_test scan_ingest ego_align)
endif()
