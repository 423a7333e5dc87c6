# Writes INPUT's text into OUTPUT as a C++ raw string literal.
file(READ ${INPUT} CONTENT)
file(WRITE ${OUTPUT} "// Generated from scenes/whitted.json by cli/EmbedScene.cmake.\n#pragma once\n"
     "namespace sightline {\ninline constexpr const char* kDefaultSceneText = R\"SIGHTLINE(${CONTENT})SIGHTLINE\";\n}\n")
