#include "state/contacts.hpp"

namespace breccia {

void Contacts::clear() { resize(0); }
void Contacts::resize(std::size_t n) {
  key.resize(n);
  i.resize(n);
  j.resize(n);
  for (auto* v : {&ft, &fn, &nx, &ny, &px, &py, &depth, &area}) v->resize(n);
}

void WallContacts::clear() { resize(0); }
void WallContacts::resize(std::size_t n) {
  key.resize(n);
  wall.resize(n);
  body.resize(n);
  for (auto* v : {&ft, &fn, &nx, &ny, &px, &py, &depth, &area}) v->resize(n);
}

}  // namespace breccia
