#include "state/contacts.hpp"

namespace breccia {

#define BRECCIA_RESIZE_FIELD(T, name, hash, doc) name.resize(n);

void Contacts::clear() { resize(0); }
void Contacts::resize(std::size_t n) { BRECCIA_CONTACTS_FIELDS(BRECCIA_RESIZE_FIELD) }

void WallContacts::clear() { resize(0); }
void WallContacts::resize(std::size_t n) { BRECCIA_WALL_CONTACTS_FIELDS(BRECCIA_RESIZE_FIELD) }

#undef BRECCIA_RESIZE_FIELD

}  // namespace breccia
