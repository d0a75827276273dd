# Batch morphing with make: every pair below becomes out/<name>.svg, and
# `make -j` runs as many regmorph processes at once as you allow. Each process
# is independent (reads two files, writes one, shares nothing), so jobs never
# wait for each other; -j N with N = number of cores is the useful maximum.
#
#   make -C samples/batch -j2            # all pairs, two at a time
#   make -C samples/batch -j2 FRAMES=30  # options go to every job
#   make -C samples/batch clean
#
# A pair is "name: source target [extra regmorph options]" in PAIRS below;
# add your own lines. Outputs are written atomically (no partial file if a job
# fails), and make stops starting new jobs after a failure unless you pass -k.

SAMPLES  := ..
OUT      := out
REGMORPH ?= $(abspath ../../.venv/bin/regmorph)
FRAMES   ?= 60
OPTS     ?=

# name | source | target | extra options ("-" for none)
PAIRS := \
  star-pentagon|bootstrap-star-fill.svg|bootstrap-pentagon-fill.svg|- \
  caret-lightning|bootstrap-caret-up-fill.svg|bootstrap-lightning-charge-fill.svg|- \
  sans-serif-S|dejavusans-S.svg|dejavuserif-S.svg|- \
  sans-serif-O|dejavusans-O.svg|dejavuserif-O.svg|- \
  sans-serif-a|glyph-dejavusans-a.svg|glyph-dejavuserif-a.svg|- \
  bold-mono-a|glyph-dejavusans-bold-a.svg|glyph-dejavusansmono-a.svg|- \
  elevenlabs-simpleanalytics|si-elevenlabs.svg|si-simpleanalytics.svg|--unpaired=shrink \
  pentagon-star|bootstrap-pentagon-fill.svg|bootstrap-star-fill.svg|-

field   = $(word $(2),$(subst |, ,$(1)))
NAMES  := $(foreach p,$(PAIRS),$(call field,$(p),1))
TARGETS := $(addprefix $(OUT)/,$(addsuffix .svg,$(NAMES)))

.PHONY: all clean
all: $(TARGETS)

# One rule per pair, so that each output depends on its own two inputs.
define PAIR_RULE
$(OUT)/$(call field,$(1),1).svg: $(SAMPLES)/$(call field,$(1),2) $(SAMPLES)/$(call field,$(1),3) | $(OUT)
	$(REGMORPH) morph $$^ -o $$@ --frames $(FRAMES) -q $(filter-out -,$(call field,$(1),4)) $(OPTS)
endef
$(foreach p,$(PAIRS),$(eval $(call PAIR_RULE,$(p))))

$(OUT):
	mkdir -p $@

clean:
	rm -rf $(OUT)
