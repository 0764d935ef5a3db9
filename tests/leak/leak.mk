# tests/leak: the FMU life-cycle leak check.  Included by the top Makefile.
#
#   make test-leaks   1000 instantiate / step / get, set and (de)serialise
#                     state / free cycles of every FMU under LeakSanitizer
#                     (the ASan build in $(BUILD)/asan); fails on any leak.

LEAK_CYCLES ?= 1000
LEAK_BIN    := $(BUILD)/tests/fmu_lifecycle

.PHONY: test-leaks leak-check
test-leaks: deps fmus $(TEST_FMUS) lcm-types
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/asan OPT=-O1 SAN="$(ASAN_FLAGS)" leak-check

# Only meaningful under LeakSanitizer: test-leaks provides it.
leak-check: $(LEAK_BIN) $(FMUS) $(TEST_FMUS)
	$(if $(findstring address,$(SAN)),,$(error leak-check needs the ASan build: run make test-leaks))
	$(Q)ASAN_OPTIONS=detect_leaks=1 $(LEAK_BIN) $(LEAK_CYCLES) $(FMUS) $(TEST_FMUS)

$(LEAK_BIN): tests/leak/fmu_lifecycle.c $(CO_LIBA) $(SH_LIBA)
	@mkdir -p $(@D)
	@echo "CC   $@"
	$(Q)$(CC) $(CO_CFLAGS) -o $@ $< $(CO_LIBA) $(SH_LIBA) $(CO_LIBS) $(SH_LIBS)
