# The C library: build and install.
#   make                         libdem2d.a and libdem2d.so in $(CARGO_TARGET_DIR)/capi
#   make install PREFIX=/opt/dem2d   libdem2d.a, libdem2d.so with its soname,
#                                dem2d.h and the pkg-config file dem2d.pc
#                                (DESTDIR for staged installs; LIBDIR,
#                                INCLUDEDIR and PKGCONFIGDIR to override)
#   make uninstall PREFIX=...    removes what install put there
# Then: cc prog.c $(pkg-config --cflags --libs dem2d)
# The one build recipe (Cargo.toml, the README and docs/ARCHITECTURE.md give
# the same line; profile capi is release with panic = "abort"), to which
# `make` adds the soname:
#   cargo rustc --profile capi --lib --features capi --crate-type staticlib --crate-type cdylib
# The C examples' tests build through `make lib` too (tests/c_examples.rs).
CARGO            ?= cargo
CARGO_TARGET_DIR ?= target
PREFIX           ?= /usr/local
LIBDIR           ?= $(PREFIX)/lib
INCLUDEDIR       ?= $(PREFIX)/include
PKGCONFIGDIR     ?= $(LIBDIR)/pkgconfig
DESTDIR          ?=

OUT     := $(CARGO_TARGET_DIR)/capi
VERSION := $(shell sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)
MAJOR   := $(word 1,$(subst ., ,$(VERSION)))
MINOR   := $(word 2,$(subst ., ,$(VERSION)))
# The shared library's soname: libdem2d.so.<major>, or libdem2d.so.0.<minor>
# for 0.y versions (in semver a 0.y minor is the compatible series; the
# convention of cargo-c). Linux and the BSDs (GNU-style linkers).
SERIES  := $(if $(filter 0,$(MAJOR)),0.$(MINOR),$(MAJOR))
SONAME  := libdem2d.so.$(SERIES)
comma   := ,
LINK    := $(if $(filter Darwin,$(shell uname -s)),,-C link-arg=-Wl$(comma)-soname$(comma)$(SONAME))

all: lib

# cargo decides what is stale.
lib:
	CARGO_TARGET_DIR=$(CARGO_TARGET_DIR) $(CARGO) rustc --profile capi --lib --features capi \
	  --crate-type staticlib --crate-type cdylib -- $(LINK)

install: lib
	install -d $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -m 644 $(OUT)/libdem2d.a $(DESTDIR)$(LIBDIR)/libdem2d.a
	install -m 755 $(OUT)/libdem2d.so $(DESTDIR)$(LIBDIR)/libdem2d.so.$(VERSION)
	ln -sf libdem2d.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libdem2d.so
	install -m 644 include/dem2d.h $(DESTDIR)$(INCLUDEDIR)/dem2d.h
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	  -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' -e 's|@VERSION@|$(VERSION)|' \
	  dem2d.pc.in > $(DESTDIR)$(PKGCONFIGDIR)/dem2d.pc

uninstall:
	rm -f $(DESTDIR)$(LIBDIR)/libdem2d.a $(DESTDIR)$(LIBDIR)/libdem2d.so \
	  $(DESTDIR)$(LIBDIR)/$(SONAME) $(DESTDIR)$(LIBDIR)/libdem2d.so.$(VERSION) \
	  $(DESTDIR)$(INCLUDEDIR)/dem2d.h $(DESTDIR)$(PKGCONFIGDIR)/dem2d.pc

.PHONY: all lib install uninstall
