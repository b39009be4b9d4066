/// \file FaissIo.hpp
/// \brief FAISS index (de)serialization inside a grainlab index file, with FAISS
///        exceptions turned into SearchError naming the file.
#pragma once

#include <faiss/Index.h>
#include <faiss/impl/FaissException.h>
#include <faiss/index_io.h>

#include <cstdio>
#include <memory>
#include <string>

#include "search/SearchError.hpp"

namespace grainlab {
namespace search {
namespace detail {

/// \brief Append a FAISS index to an open file; a failed write (FAISS checks every fwrite
///        and names the system's reason) is a grainlab::IoError naming the file.
inline void write_faiss_index(const faiss::Index& index, std::FILE* file, const std::string& path) {
  try {
    faiss::write_index(&index, file);
  } catch (const faiss::FaissException& e) {
    fail_io("search index file '", path, "': FAISS could not write the index: ", e.what());
  }
}

/// \brief Read a FAISS index of concrete type T from the current file position.
template <class T>
std::unique_ptr<T> read_faiss_index(std::FILE* file, const std::string& path, const char* type_name) {
  std::unique_ptr<faiss::Index> base;
  try {
    base.reset(faiss::read_index(file));
  } catch (const faiss::FaissException& e) {
    fail("search index file '", path, "': FAISS could not read the index payload: ", e.what());
  }
  T* typed = dynamic_cast<T*>(base.get());
  check(typed != nullptr, "search index file '", path, "': payload is not a FAISS ", type_name);
  base.release();
  return std::unique_ptr<T>(typed);
}

}  // namespace detail
}  // namespace search
}  // namespace grainlab
