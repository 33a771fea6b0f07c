add_library(formats STATIC h5.cpp h5_object.cpp h5_dataset.cpp record_layout.cpp record_writer.cpp async_record_writer.cpp record_reader.cpp parameters.cpp checkpoint.cpp catalog.cpp sha256.cpp
            file_lock.cpp)
target_include_directories(formats PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(formats SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
# libcrypto (SHA-256) is seen only by sha256.cpp
target_link_libraries(formats PUBLIC ${HDF5_C_LIBRARIES} Threads::Threads PRIVATE OpenSSL::Crypto)
target_compile_definitions(formats PUBLIC ${HDF5_DEFINITIONS})
