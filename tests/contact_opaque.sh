#!/usr/bin/env bash
# The contact law is opaque outside src/contact/ (issue 10 section 1): wr_contact is held by
# value in many structs (wr_model_spec, the system's contacts, wr_sim), so its type stays
# complete, but its fields are private: a law is made by a constructor (wr_contact_hertz,
# _power, _linear, _linearise, _user) and read by the getters of wrsim/contact.h
# (wr_contact_get_kind, _is_hertz, _hertz_constant, _exponent, _linear_load, _linear_stiffness,
# _linear_deflection, _user_ctx). This test names every field access elsewhere: a parameter
# read law.p[k] / law->p[k], a kind compared with WR_CONTACT_*, or a positional initialiser.
# usage: contact_opaque.sh SOURCE_DIR
set -euo pipefail
cd "$1"
# Pending on another branch (src/study/harmonic.c is edited there): the sweep reads
# lin->kind and lin->p[1]; the lead replaces them with wr_contact_get_kind(lin) and
# wr_contact_linear_stiffness(lin) at merge and empties this list.
allow='^(tests/contact_opaque\.sh):'
hits=$(grep -rnE '(\.|->)p\[[0-9]\]|(\.|->)kind *[!=]= *WR_CONTACT_|\{[^}]*WR_CONTACT_(HERTZ|POWER|LINEAR|USER)' \
         src cli bench tests examples python include 2>/dev/null \
       | grep -vE '^(src/contact/|include/wrsim/contact\.h:)' | grep -vE "$allow" || true)
if [ -n "$hits" ]; then
  echo "FAIL: contact law fields read outside src/contact/ (use the getters of wrsim/contact.h):"
  echo "$hits" | sed 's/^/  /'
  exit 1
fi
echo "contact_opaque: no field of wr_contact is read outside src/contact/"
