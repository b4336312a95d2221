#pragma once
/// Who created a run or a sweep: in a lab class (`serve --students`) a student, by the id and
/// the name of their signed identity; nobody otherwise (the teacher's runs, open and token
/// modes). The service only records it; who may do what is the API's to decide.

#include <string>

namespace octosim::service {

struct Owner {
  std::string id;    // the student's id (32 hex digits); "" = no owner
  std::string name;  // their name when the run was created
  bool empty() const { return id.empty(); }
};

}  // namespace octosim::service
