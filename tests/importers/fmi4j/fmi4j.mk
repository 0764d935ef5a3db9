# The FMI4j importer harness (tests/importers/fmi4j, the Java FMI importer
# the FMU network tests run): Maven builds it into build/importers/fmi4j
# (the pom's harness.out) with its dependencies in build/m2, inside build/
# so that `make clean` removes them and a fresh clone fetches them. Built
# with the other test binaries, so Maven's downloads overlap the C build;
# Maven's output is shown only when it fails.
FMI4J_SRC := tests/importers/fmi4j
FMI4J_JAR := build/importers/fmi4j/fmi4j-harness.jar
.PHONY: fmi4j-harness
fmi4j-harness: $(FMI4J_JAR)
$(FMI4J_JAR): $(FMI4J_SRC)/pom.xml $(shell find $(FMI4J_SRC)/src -name '*.java')
	@echo "MVN  $@"
	@mkdir -p $(@D)
	$(Q)mvn -q -B -f $(FMI4J_SRC)/pom.xml -Dmaven.repo.local=$(CURDIR)/build/m2 package \
	  > $(@D)/mvn.log 2>&1 || { cat $(@D)/mvn.log; echo "fmi4j-harness: Maven failed (log above, in $(@D)/mvn.log)" >&2; exit 1; }
