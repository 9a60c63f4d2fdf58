#pragma once
// The viewer's input: SDL events (keys, mouse, window) and scripted events, both acting on the
// viewer's state. docs/viewer.md lists the keys and the script's events.
#include <SDL2/SDL.h>

#include "app/viewer_script.h"
#include "app/viewer_state.h"
#include "app/viewer_window.h"

namespace afterglow::view {

// `in`: this frame's camera input (mouse and wheel accumulate here; held keys in st.held).
// Returns true when the window's size changed (the swapchain must be rebuilt).
bool handleSdlEvent(ViewerState& st, const SDL_Event& ev, CameraInput& in, const Window& window);
void applyScriptEvent(ViewerState& st, const ScriptEvent& e, CameraInput& in, const Window& window);

}  // namespace afterglow::view
