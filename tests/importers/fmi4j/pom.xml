<?xml version="1.0" encoding="UTF-8"?>
<!-- Second FMI importer for the controller FMUs: FMI4j (JNI, not fmpy).
     Build: mvn -q -B -f tests/importers/fmi4j/pom.xml -Dmaven.repo.local=build/m2 package
     Run:   java -jar build/importers/fmi4j/fmi4j-harness.jar build/fmus/<id>.fmu
     Output goes to the top build/ folder, so `make clean` removes it and the
     source tree stays clean. -->
<project xmlns="http://maven.apache.org/POM/4.0.0"
         xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
         xsi:schemaLocation="http://maven.apache.org/POM/4.0.0 https://maven.apache.org/xsd/maven-4.0.0.xsd">
  <modelVersion>4.0.0</modelVersion>

  <groupId>gaitlearning.tests</groupId>
  <artifactId>fmi4j-harness</artifactId>
  <version>1</version>
  <packaging>jar</packaging>

  <properties>
    <project.build.sourceEncoding>UTF-8</project.build.sourceEncoding>
    <maven.compiler.release>17</maven.compiler.release>
    <!-- The harness has no unit tests of its own; pytest drives it. -->
    <maven.test.skip>true</maven.test.skip>
    <fmi4j.version>0.38.0</fmi4j.version>
    <slf4j.version>1.7.25</slf4j.version>
    <harness.out>${project.basedir}/../../../build/importers/fmi4j</harness.out>
  </properties>

  <dependencies>
    <dependency>
      <groupId>info.laht.fmi4j</groupId>
      <artifactId>fmi-import</artifactId>
      <version>${fmi4j.version}</version>
      <exclusions>
        <!-- FMI4j pulls in log4j 1.2 (unconfigured: it only warns that it has
             no appenders); slf4j-simple below sends FMI4j's log to stderr. -->
        <exclusion>
          <groupId>org.slf4j</groupId>
          <artifactId>slf4j-log4j12</artifactId>
        </exclusion>
      </exclusions>
    </dependency>
    <!-- fmi-import declares the Kotlin runtime as runtime-only, but its
         ModelVariables type extends a Kotlin marker interface, so javac needs
         it too.  Same version fmi-import 0.38.0 was built with. -->
    <dependency>
      <groupId>org.jetbrains.kotlin</groupId>
      <artifactId>kotlin-stdlib</artifactId>
      <version>1.7.10</version>
    </dependency>
    <dependency>
      <groupId>org.slf4j</groupId>
      <artifactId>slf4j-simple</artifactId>
      <version>${slf4j.version}</version>
      <scope>runtime</scope>
    </dependency>
  </dependencies>

  <build>
    <directory>${harness.out}/target</directory>
    <!-- Plugin versions pinned so a fresh machine resolves the same build. -->
    <plugins>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-resources-plugin</artifactId>
        <version>3.3.1</version>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-compiler-plugin</artifactId>
        <version>3.11.0</version>
        <configuration>
          <compilerArgs><arg>-Xlint:all</arg><arg>-Werror</arg></compilerArgs>
        </configuration>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-surefire-plugin</artifactId>
        <version>3.1.2</version>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-dependency-plugin</artifactId>
        <version>3.6.1</version>
        <executions>
          <execution>
            <id>runtime-classpath</id>
            <phase>package</phase>
            <goals><goal>copy-dependencies</goal></goals>
            <configuration>
              <includeScope>runtime</includeScope>
              <outputDirectory>${harness.out}/lib</outputDirectory>
            </configuration>
          </execution>
        </executions>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-jar-plugin</artifactId>
        <version>3.3.0</version>
        <configuration>
          <finalName>fmi4j-harness</finalName>
          <!-- Always rewrite, so the jar's mtime tells the pytest that the
               build is current. -->
          <forceCreation>true</forceCreation>
          <outputDirectory>${harness.out}</outputDirectory>
          <archive>
            <manifest>
              <mainClass>gaitlearning.fmi4j.StepTwoInstances</mainClass>
              <!-- lib/ beside the jar holds the jars copy-dependencies wrote,
                   so `java -jar` needs no class path. -->
              <addClasspath>true</addClasspath>
              <classpathPrefix>lib/</classpathPrefix>
            </manifest>
          </archive>
        </configuration>
      </plugin>
    </plugins>
  </build>
</project>
