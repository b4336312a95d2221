// Who may do what in the three modes (http/access.hpp), on plain requests.
#include "http/access.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "http/api.hpp"
#include "identity/crypto.hpp"

namespace octosim::http {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Request request(std::vector<std::pair<std::string, std::string>> headers = {}) {
  Request r;
  r.method = "POST";
  r.path = "/api/runs";
  r.headers = std::move(headers);
  return r;
}

class AccessTest : public ::testing::Test {
 protected:
  AccessTest() {
    students_.token = "T";
    students_.students = true;
    students_.student_key = identity::random_bytes(32);
    token_.token = "T";
  }
  std::string cookie_of(const identity::StudentIdentity& who, const ApiOptions& o) {
    return std::string(kStudentCookie) + "=" + identity::sign_student(who, o.student_key);
  }
  ApiOptions open_, token_, students_;
  identity::StudentIdentity ada_{identity::new_student_id(), "Ada", now_s()};
  identity::StudentIdentity bob_{identity::new_student_id(), "Bob", now_s()};
};

TEST_F(AccessTest, TheModeFollowsTheOptions) {
  EXPECT_EQ(Access(open_).mode(), AccessMode::open);
  EXPECT_EQ(Access(token_).mode(), AccessMode::token);
  EXPECT_EQ(Access(students_).mode(), AccessMode::students);
  EXPECT_STREQ(to_string(AccessMode::students), "students");
}

TEST_F(AccessTest, TheTeacherByBearerOrQueryToken) {
  const Access a(students_);
  EXPECT_TRUE(a.caller(request({{"authorization", "Bearer T"}})).teacher());
  EXPECT_FALSE(a.caller(request({{"authorization", "Bearer X"}})).teacher());
  EXPECT_FALSE(a.caller(request({{"authorization", "T"}})).teacher());
  EXPECT_TRUE(a.caller(request(), "T").teacher());
  EXPECT_FALSE(a.caller(request(), "TT").teacher());
  EXPECT_FALSE(Access(open_).caller(request({{"authorization", "Bearer "}})).teacher());
}

TEST_F(AccessTest, AStudentByTheirCookieAmongOthers) {
  const Access a(students_);
  const Caller c = a.caller(request({{"cookie", "theme=dark; " + cookie_of(ada_, students_) + "; x=1"}}));
  ASSERT_TRUE(c.student());
  EXPECT_EQ(c.id, ada_.id);
  EXPECT_EQ(c.name, "Ada");
  EXPECT_EQ(c.as_owner().id, ada_.id);
  // Not in the other modes, not under another key, not from a foreign Origin.
  ApiOptions other = students_;
  other.student_key = identity::random_bytes(32);
  EXPECT_FALSE(Access(other).caller(request({{"cookie", cookie_of(ada_, students_)}})).student());
  ApiOptions as_token = students_;
  as_token.students = false;
  EXPECT_FALSE(Access(as_token).caller(request({{"cookie", cookie_of(ada_, students_)}})).student());
  EXPECT_FALSE(a.caller(request({{"cookie", cookie_of(ada_, students_)},
                                 {"origin", "http://evil.example"},
                                 {"host", "class.example:8080"}}))
                   .student());
  EXPECT_TRUE(a.caller(request({{"cookie", cookie_of(ada_, students_)},
                                {"origin", "http://class.example:8080"},
                                {"host", "class.example:8080"}}))
                  .student());
  // An identity past its age.
  identity::StudentIdentity old = ada_;
  old.issued_at -= students_.student_cookie_max_age_s + 10;
  EXPECT_FALSE(a.caller(request({{"cookie", cookie_of(old, students_)}})).student());
}

TEST_F(AccessTest, OwnersTheTeacherAndNobody) {
  const Access a(students_);
  const Caller ada = a.caller(request({{"cookie", cookie_of(ada_, students_)}}));
  const Caller bob = a.caller(request({{"cookie", cookie_of(bob_, students_)}}));
  const Caller teacher = a.caller(request({{"authorization", "Bearer T"}}));
  const Caller nobody = a.caller(request());
  const service::Owner adas{ada_.id, "Ada"}, none{};
  EXPECT_FALSE(a.may_change(ada, &adas, "run", "cancel"));
  EXPECT_FALSE(a.may_change(teacher, nullptr, "run", "cancel"));
  EXPECT_FALSE(a.needs_owner(teacher));
  EXPECT_TRUE(a.needs_owner(bob));
  const auto r = a.may_change(bob, &adas, "run", "cancel");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(r->slug, "not-owner");
  EXPECT_EQ(r->detail, "this run belongs to \"Ada\": only they or the teacher may cancel it");
  const auto teachers = a.may_change(ada, &none, "sweep", "delete");
  ASSERT_TRUE(teachers);
  EXPECT_NE(teachers->detail.find("only the teacher may delete it"), std::string::npos) << teachers->detail;
  const auto anon = a.may_change(nobody, nullptr, "run", "command");
  ASSERT_TRUE(anon);
  EXPECT_EQ(anon->status, 401);
  EXPECT_NE(anon->detail.find("POST /api/session"), std::string::npos) << anon->detail;
  EXPECT_FALSE(a.may_create(ada));
  EXPECT_FALSE(a.may_create(teacher));
  EXPECT_TRUE(a.may_create(nobody));
}

TEST_F(AccessTest, TheOtherModesAsBefore) {
  const Access open(open_), token(token_);
  const Caller nobody;
  EXPECT_FALSE(open.may_create(nobody));
  EXPECT_FALSE(open.may_change(nobody, nullptr, "run", "delete"));
  const auto r = token.may_change(nobody, nullptr, "run", "delete");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(r->detail, "this server needs Authorization: Bearer <token> to create, change or delete");
  EXPECT_FALSE(
      token.may_change(token.caller(request({{"authorization", "Bearer T"}})), nullptr, "run", "delete"));
}

TEST_F(AccessTest, TheCookieAttributes) {
  const Access a(students_);
  const std::string set = a.set_cookie(ada_);
  EXPECT_EQ(set.rfind("octosim_student=", 0), 0u) << set;
  EXPECT_NE(set.find("; Max-Age=604800"), std::string::npos) << set;
  EXPECT_NE(set.find("; HttpOnly"), std::string::npos) << set;
  EXPECT_NE(set.find("; SameSite=Strict"), std::string::npos) << set;
  EXPECT_NE(set.find("; Path=/"), std::string::npos) << set;
  const std::string value = set.substr(16, set.find(';') - 16);
  EXPECT_TRUE(a.caller(request({{"cookie", "octosim_student=" + value}})).student());
  EXPECT_EQ(a.clear_cookie().rfind("octosim_student=; Max-Age=0", 0), 0u) << a.clear_cookie();
}

}  // namespace
}  // namespace octosim::http
