/* Writes an FMU's modelDescription.xml, or its documentation/index.html,
 * from its variable table.
 *
 * Built and run on the build machine, linked with the same model file as
 * the FMU binary, so the description, the documentation, the value
 * references and the GUID can never drift apart.
 *   fmu_xml SOURCE.c... > modelDescription.xml
 *   fmu_xml --html > documentation/index.html
 * (the sources are listed for importers that rebuild the binary).
 *
 * The dependencies of the initial unknowns are found by running the
 * model's own check and setup with every known perturbed (fmu_deps.c);
 * outputs change only in fmi2DoStep, so they have no direct dependency. */
#include "fmu_deps.h"
#include "fmu_model.h"

#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define M (&fmu_the_model)

#ifndef FMU_VERSION
#define FMU_VERSION "0"
#endif
#define FMU_AUTHOR "gait-learning project (controller_fmu)"
/* The project's licence (LICENSE at the top, shipped in the archive as
 * documentation/LICENSE.txt). */
#define FMU_COPYRIGHT "Copyright (c) 2026, the gait-learning project contributors"
#define FMU_LICENSE "BSD 2-Clause License (SPDX: BSD-2-Clause); full text in documentation/LICENSE.txt"
/* The vendor annotation that says what the FMU drives (sim_host checks it). */
#define TOOL_NAME "gait-learning"

static const char *causality(fmu_causality k)
{
    static const char *const s[] = {"parameter", "input", "output", "local"};
    return s[k];
}

/* Parameters are fixed; discrete signals change only at communication
 * points; joint angles and the like are continuous inputs. */
static const char *variability(const fmu_var_group *g)
{
    if (g->causality == FMU_PARAMETER)
        return "fixed";
    if (g->causality == FMU_INPUT && g->type == FMU_REAL)
        return "continuous";
    return "discrete";
}

static void print_escaped(const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", stdout); break;
        case '>': fputs("&gt;", stdout); break;
        case '&': fputs("&amp;", stdout); break;
        case '"': fputs("&quot;", stdout); break;
        default: putchar(*s);
        }
    }
}

/* The type's whole range is the XML default and is not written. */
static bool is_default_bound(double x, fmu_type t)
{
    if (t == FMU_INTEGER)
        return x <= INT32_MIN || x >= INT32_MAX;
    return fabs(x) >= DBL_MAX;
}

static void print_number(const char *attr, double x, fmu_type t)
{
    if (t == FMU_INTEGER)
        printf(" %s=\"%d\"", attr, (int)x);
    else
        printf(" %s=\"%.17g\"", attr, x);
}

static const char *type_element(const fmu_var_group *g)
{
    if (g->enumeration)
        return "Enumeration";
    return g->type == FMU_REAL ? "Real" : "Integer";
}

static void print_variable(uint32_t vr, const fmu_var *v)
{
    const fmu_var_group *g = v->group;
    char name[96];
    fmu_var_name(v, name, sizeof name);
    bool has_start = g->causality == FMU_PARAMETER || g->causality == FMU_INPUT;
    printf("    <ScalarVariable name=\"%s\" valueReference=\"%u\" causality=\"%s\" "
           "variability=\"%s\"",
           name, (unsigned)vr, causality(g->causality), variability(g));
    if (g->causality == FMU_PARAMETER)
        printf(" initial=\"exact\"");
    else if (!has_start)
        printf(" initial=\"calculated\"");
    printf(" description=\"");
    print_escaped(g->description);
    printf("\">\n      <%s", type_element(g));
    if (g->enumeration)
        printf(" declaredType=\"%s\"", g->enumeration->name);
    if (g->unit)
        printf(" unit=\"%s\"", g->unit);
    if (g->unit && strcmp(g->unit, "rad") == 0)
        printf(" displayUnit=\"deg\"");
    if (!is_default_bound(g->min, g->type))
        print_number("min", g->min, g->type);
    if (!is_default_bound(g->max, g->type))
        print_number("max", g->max, g->type);
    if (has_start)
        print_number("start", fmu_var_start(v), g->type);
    printf("/>\n    </ScalarVariable>\n");
}

static bool unit_used(const char *unit)
{
    for (size_t i = 0; i < M->n_groups; i++)
        if (M->groups[i].unit && strcmp(M->groups[i].unit, unit) == 0)
            return true;
    return false;
}

/* The units the variables use, and no other (rad shows as deg). */
static void print_unit_definitions(void)
{
    static const char *const units[][2] = {
        {"s", "<BaseUnit s=\"1\"/>"},
        {"rad", "<BaseUnit rad=\"1\"/><DisplayUnit name=\"deg\" factor=\"57.295779513082323\"/>"},
        {"rad/s", "<BaseUnit s=\"-1\" rad=\"1\"/>"},
        {"m/s", "<BaseUnit m=\"1\" s=\"-1\"/>"},
        {"Hz", "<BaseUnit s=\"-1\"/>"},
        {"m", "<BaseUnit m=\"1\"/>"}};
    printf("  <UnitDefinitions>\n");
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (unit_used(units[i][0]))
            printf("    <Unit name=\"%s\">%s</Unit>\n", units[i][0], units[i][1]);
    printf("  </UnitDefinitions>\n");
}

/* Each Enumeration type once, in the order of first use. */
static void print_type_definitions(void)
{
    bool any = false;
    for (size_t i = 0; i < M->n_groups; i++) {
        const fmu_enum *e = M->groups[i].enumeration;
        bool first = e != NULL;
        for (size_t j = 0; first && j < i; j++)
            first = M->groups[j].enumeration != e;
        if (!first)
            continue;
        if (!any)
            printf("  <TypeDefinitions>\n");
        any = true;
        printf("    <SimpleType name=\"%s\">\n      <Enumeration>\n", e->name);
        for (int k = 0; k < e->n_items; k++) {
            printf("        <Item name=\"%s\" value=\"%d\" description=\"", e->items[k], k);
            print_escaped(e->item_descriptions[k]);
            printf("\"/>\n");
        }
        printf("      </Enumeration>\n    </SimpleType>\n");
    }
    if (any)
        printf("  </TypeDefinitions>\n");
}

static void print_unknowns(const char *element, const fmu_deps *deps)
{
    size_t n = fmu_var_count(M);
    printf("    <%s>\n", element);
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        fmu_var_lookup(M, vr, &v);
        if (v.group->causality != FMU_OUTPUT)
            continue;
        printf("      <Unknown index=\"%u\" dependencies=\"", (unsigned)vr + 1);
        const char *sep = "";
        for (uint32_t k = 0; deps && k < n; k++)
            if (fmu_deps_get(deps, vr, k)) {
                printf("%s%u", sep, (unsigned)k + 1);
                sep = " ";
            }
        printf("\"/>\n");
    }
    printf("    </%s>\n", element);
}

static int model_description(int argc, char **argv, const fmu_deps *deps)
{
    char guid[40];
    fmu_guid(M, guid);
    size_t n = fmu_var_count(M);

    printf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    printf("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"%s\" guid=\"%s\"\n"
           "  description=\"", M->name, guid);
    print_escaped(M->description);
    printf("\"\n  author=\"%s\" version=\"%s\"\n  copyright=\"%s\"\n  license=\"%s\"\n", FMU_AUTHOR,
           FMU_VERSION, FMU_COPYRIGHT, FMU_LICENSE);
    printf("  generationTool=\"gait-learning controller_fmu/fmi/fmu_xml.c\"\n"
           "  variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">\n");
    printf("  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"true\"\n"
           "    canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\"\n"
           "    canSerializeFMUstate=\"true\">\n",
           M->identifier);
    /* No file names: a binary-only FMU (the physics FMU needs ODE). */
    if (argc > 1)
        printf("    <SourceFiles>\n");
    for (int i = 1; i < argc; i++) {
        const char *base = strrchr(argv[i], '/');
        printf("      <File name=\"%s\"/>\n", base ? base + 1 : argv[i]);
    }
    printf("%s  </CoSimulation>\n", argc > 1 ? "    </SourceFiles>\n" : "");
    print_unit_definitions();
    print_type_definitions();
    printf("  <LogCategories>\n"
           "    <Category name=\"logEvents\" description=\"initialisation and iteration events\"/>\n"
           "    <Category name=\"logStatusWarning\"/>\n    <Category name=\"logStatusDiscard\"/>\n"
           "    <Category name=\"logStatusError\" description=\"bad calls and values (always on)\"/>\n"
           "    <Category name=\"logStatusFatal\"/>\n"
           "    <Category name=\"logAll\" description=\"every message\"/>\n  </LogCategories>\n");
    printf("  <DefaultExperiment startTime=\"0\" stopTime=\"%g\" stepSize=\"%g\"/>\n",
           M->default_stop, M->default_step);
    printf("  <VendorAnnotations>\n    <Tool name=\"%s\">\n"
           "      <Module types=\"%s\" actuators=\"%d\"/>\n    </Tool>\n  </VendorAnnotations>\n",
           TOOL_NAME, M->module_types, M->actuators);
    printf("  <ModelVariables>\n");
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        fmu_var_lookup(M, vr, &v);
        printf("    <!-- index %u -->\n", (unsigned)vr + 1);
        print_variable(vr, &v);
    }
    printf("  </ModelVariables>\n  <ModelStructure>\n");
    /* An input changes no output before the next fmi2DoStep. */
    print_unknowns("Outputs", NULL);
    print_unknowns("InitialUnknowns", deps);
    printf("  </ModelStructure>\n</fmiModelDescription>\n");
    return ferror(stdout) ? 1 : 0;
}

/* ---- documentation/index.html ------------------------------------------ */

static void html_escaped(const char *s)
{
    print_escaped(s);
}

static void html_range(const fmu_var_group *g)
{
    if (g->enumeration) {
        for (int k = 0; k < g->enumeration->n_items; k++)
            printf("%s%d = %s", k ? ", " : "", k, g->enumeration->items[k]);
        return;
    }
    bool lo = !is_default_bound(g->min, g->type), hi = !is_default_bound(g->max, g->type);
    if (!lo && !hi) {
        printf("any%s", g->type == FMU_REAL ? " finite number" : " 32-bit integer");
        return;
    }
    if (g->type == FMU_INTEGER)
        printf("%s%.0f .. %.0f", "", lo ? g->min : (double)INT32_MIN, hi ? g->max : (double)INT32_MAX);
    else
        printf("[%.6g, %.6g]", lo ? g->min : -DBL_MAX, hi ? g->max : DBL_MAX);
}

static void html_group(const fmu_var_group *g, uint32_t first_vr)
{
    printf("<tr><td><code>%s", g->name);
    for (int d = 0; d < 3 && g->dim[d]; d++)
        printf("%s1..%u", d ? "," : "[", (unsigned)g->dim[d]);
    printf("%s</code></td><td>%u", g->dim[0] ? "]" : "", (unsigned)first_vr);
    if (fmu_group_count(g) > 1)
        printf("..%u", (unsigned)(first_vr + fmu_group_count(g) - 1));
    printf("</td><td>%s</td><td>%s</td><td>%s</td><td>", causality(g->causality),
           type_element(g), g->unit ? g->unit : "");
    html_range(g);
    printf("</td><td>");
    if (g->causality == FMU_PARAMETER || g->causality == FMU_INPUT) {
        if (g->starts)
            printf("per element");
        else
            printf(g->type == FMU_REAL ? "%.6g" : "%.0f", g->start);
    }
    printf("</td><td>");
    html_escaped(g->description);
    printf("</td></tr>\n");
}

static int documentation(void)
{
    char guid[40];
    fmu_guid(M, guid);
    printf("<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">"
           "<title>%s</title>\n<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}"
           "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;"
           "vertical-align:top;text-align:left}</style></head>\n<body>\n", M->name);
    printf("<h1>%s (<code>%s</code>)</h1>\n<p>", M->name, M->identifier);
    html_escaped(M->description);
    printf(".</p>\n<p>FMI 2.0 Co-Simulation, version %s, GUID <code>%s</code>. "
           "Drives module types <code>%s</code>, %d joint(s) each. "
           "Generated from the FMU's variable table by <code>controller_fmu/fmi/fmu_xml.c</code>, "
           "like its modelDescription.xml.</p>\n<p>%s. Licence: "
           "<a href=\"LICENSE.txt\">%s</a>.</p>\n",
           FMU_VERSION, guid, M->module_types, M->actuators, FMU_COPYRIGHT, FMU_LICENSE);
    printf("<h2>Use</h2>\n<ul>\n"
           "<li>Names are structured and 1-based (<code>msg_in[3]</code>, <code>entry[2,1]</code>); "
           "values that are indices (an <code>entry</code>'s chosen set-point, an action) are "
           "0-based, and -1 marks an unused entry.</li>\n"
           "<li>Inputs set before <code>fmi2DoStep(tc, h)</code> are the values at tc; outputs "
           "change only in <code>fmi2DoStep</code> (no direct feed-through: every output's "
           "<code>dependencies</code> is empty), so modules can be wired in a ring without an "
           "algebraic loop.</li>\n"
           "<li>Message words: bits 24..30 the type, bits 0..23 the payload; 0 = none. "
           "SYNC = 1 carries the iteration its sender has just started. Wire each connector's "
           "<code>msg_out[c]</code> to the neighbour's <code>msg_in[c']</code> at that "
           "connector.</li>\n"
           "<li>The reward of iteration k goes in as <code>reward</code> with "
           "<code>reward_count = k + 1</code> (the rewards broadcast so far); it ends iteration "
           "k. A count of 0, what a master sends on an input it has no value for, is no reward: "
           "it ends nothing.</li>\n"
           "<li>A step may be any length: every iteration boundary inside it is taken, and the "
           "outputs after it are those for its end, as after fine steps; a "
           "gait-table FMU refuses (fmi2Discard, with a message) a step longer than one table row, "
           "period / rows.</li>\n"
           "<li>A value outside a variable's range is refused with fmi2Error and a logged "
           "message; so is a serialised FMU state that is damaged or of another FMU.</li>\n"
           "</ul>\n");
    printf("<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>value references</th>"
           "<th>causality</th><th>type</th><th>unit</th><th>allowed</th><th>start</th>"
           "<th>meaning</th></tr>\n");
    uint32_t vr = 0;
    for (size_t i = 0; i < M->n_groups; i++) {
        html_group(&M->groups[i], vr);
        vr += (uint32_t)fmu_group_count(&M->groups[i]);
    }
    printf("</table>\n</body>\n</html>\n");
    return ferror(stdout) ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--html") == 0)
        return documentation();
    fmu_deps *deps = fmu_deps_initial(M);
    if (!deps) {
        fprintf(stderr, "fmu_xml: out of memory\n");
        return 1;
    }
    int rc = model_description(argc, argv, deps);
    fmu_deps_free(deps);
    return rc;
}
