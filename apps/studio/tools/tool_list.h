// The tools, one line each, in toolbar order (key 1, 2, ... selects them). Each line names a
// tool whose file tools/<name>_tool.cpp defines `std::unique_ptr<Tool> make<Name>Tool()`.
// tool.cpp includes this list twice: once to declare the make functions, once to call them.
// No include guard, on purpose.
CUTAWAY_STUDIO_TOOL(Sketch)
CUTAWAY_STUDIO_TOOL(CutExplorer)
CUTAWAY_STUDIO_TOOL(Section)
CUTAWAY_STUDIO_TOOL(Paint)
CUTAWAY_STUDIO_TOOL(Deform)
CUTAWAY_STUDIO_TOOL(CopyPaste)
