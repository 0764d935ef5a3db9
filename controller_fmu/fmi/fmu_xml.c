/* Writes an FMU's modelDescription.xml from its variable table.
 *
 * Built and run on the build machine, linked with the same model file as
 * the FMU binary, so the description, the value references and the GUID
 * can never drift apart.  Usage: fmu_xml SOURCE.c... > modelDescription.xml
 * (the sources are listed for importers that rebuild the binary). */
#include "fmu_model.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#define M (&fmu_the_model)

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

/* Descriptions are plain text; escape what XML attributes cannot hold. */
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

static void print_number(const char *attr, double x, fmu_type t)
{
    if (!isfinite(x))
        return;
    if (t == FMU_INTEGER)
        printf(" %s=\"%d\"", attr, (int)x);
    else
        printf(" %s=\"%.17g\"", attr, x);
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
    printf("\">\n      <%s", g->type == FMU_REAL ? "Real" : "Integer");
    if (g->unit)
        printf(" unit=\"%s\"", g->unit);
    print_number("min", g->min, g->type);
    print_number("max", g->max, g->type);
    if (has_start)
        print_number("start", fmu_var_start(v), g->type);
    printf("/>\n    </ScalarVariable>\n");
}

int main(int argc, char **argv)
{
    char guid[40];
    fmu_guid(M, guid);
    size_t n = fmu_var_count(M);

    printf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    printf("<fmiModelDescription fmiVersion=\"2.0\" modelName=\"%s\" guid=\"%s\"\n"
           "  description=\"", M->name, guid);
    print_escaped(M->description);
    printf("\"\n"
           "  generationTool=\"gait-learning controller_fmu/fmi/fmu_xml.c\"\n"
           "  variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">\n");
    printf("  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"true\"\n"
           "    canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\"\n"
           "    canSerializeFMUstate=\"true\">\n    <SourceFiles>\n",
           M->identifier);
    for (int i = 1; i < argc; i++) {
        const char *base = strrchr(argv[i], '/');
        printf("      <File name=\"%s\"/>\n", base ? base + 1 : argv[i]);
    }
    printf("    </SourceFiles>\n  </CoSimulation>\n");
    printf("  <UnitDefinitions>\n"
           "    <Unit name=\"s\"><BaseUnit s=\"1\"/></Unit>\n"
           "    <Unit name=\"rad\"><BaseUnit rad=\"1\"/>"
           "<DisplayUnit name=\"deg\" factor=\"57.295779513082323\"/></Unit>\n"
           "    <Unit name=\"rad/s\"><BaseUnit s=\"-1\" rad=\"1\"/></Unit>\n"
           "    <Unit name=\"m/s\"><BaseUnit m=\"1\" s=\"-1\"/></Unit>\n"
           "  </UnitDefinitions>\n");
    printf("  <LogCategories>\n"
           "    <Category name=\"logEvents\" description=\"initialisation and iteration events\"/>\n"
           "    <Category name=\"logStatusWarning\"/>\n    <Category name=\"logStatusDiscard\"/>\n"
           "    <Category name=\"logStatusError\" description=\"bad calls and values (always on)\"/>\n"
           "    <Category name=\"logStatusFatal\"/>\n"
           "    <Category name=\"logAll\" description=\"every message\"/>\n  </LogCategories>\n");
    printf("  <DefaultExperiment startTime=\"0\" stepSize=\"%g\"/>\n", M->default_step);
    printf("  <ModelVariables>\n");
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        fmu_var_lookup(M, vr, &v);
        printf("    <!-- index %u -->\n", (unsigned)vr + 1);
        print_variable(vr, &v);
    }
    printf("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        fmu_var_lookup(M, vr, &v);
        if (v.group->causality == FMU_OUTPUT)
            printf("      <Unknown index=\"%u\"/>\n", (unsigned)vr + 1);
    }
    printf("    </Outputs>\n    <InitialUnknowns>\n");
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        fmu_var_lookup(M, vr, &v);
        if (v.group->causality == FMU_OUTPUT)
            printf("      <Unknown index=\"%u\"/>\n", (unsigned)vr + 1);
    }
    printf("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    return ferror(stdout) ? 1 : 0;
}
