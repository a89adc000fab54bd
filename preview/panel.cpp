// panel.cpp — the parameter panel: Dear ImGui (Debian's libimgui-dev, with
// its GLFW and OpenGL2 backends) behind the C interface of pv_int.h.  The one
// C++ file of the window; it reads and writes the shader's pv_param values.
//
// A float gets a slider over pv_param's range (ctrl-click types a value
// outside it), a colour a picker, a point/vector/normal three fields, a
// string a text field; arrays and outputs are listed, not edited.  Right
// click on a widget resets it; "reset" resets them all.
#include "pv_int.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>

#include <cstdio>
#include <cstring>

static char rib_line[4096];

int pv_panel_init(void *glfw_window)
{
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow *>(glfw_window), true))
        return -1;
    if (!ImGui_ImplOpenGL2_Init())
        return -1;
    return 0;
}

int pv_panel_wants_mouse(void) { return ImGui::GetIO().WantCaptureMouse ? 1 : 0; }
int pv_panel_wants_keyboard(void) { return ImGui::GetIO().WantCaptureKeyboard ? 1 : 0; }

static const char *type_word(int t)
{
    static const char *const w[] = {"float", "color", "point", "vector", "normal", "string", "matrix", "?"};
    return w[t >= 0 && t <= PV_T_OTHER ? t : PV_T_OTHER];
}

void pv_panel_frame(pv_app *app, pv_panel_state *st, double fps)
{
    ImGui_ImplOpenGL2_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    // top right, out of the object's way; the user may move it
    ImGuiIO &io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8, 8), ImGuiCond_FirstUseEver, ImVec2(1, 0));
    // fixed width, height following the contents (an error message grows it)
    ImGui::SetNextWindowSizeConstraints(ImVec2(300, 0), ImVec2(300, io.DisplaySize.y - 16));
    ImGui::SetNextWindowBgAlpha(0.8f);
    ImGui::Begin("slpreview", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    pv_shader *sh = app->shader;
    ImGui::Text("%s %s  %s", pv_role_name(pv_shader_role(sh)), pv_shader_name(sh),
                pv_shader_path(sh));
    ImGui::Text("%.1f ms / re-shade   %.0f fps   %ld points", app->shade_ms, fps, app->mesh.points);
    if (app->note[0])
        ImGui::TextWrapped("%s", app->note);
    if (app->error[0]) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.35f, 0.3f, 1));
        ImGui::TextWrapped("%s", app->error);
        ImGui::PopStyleColor();
    }
    const char *objs[PV_OBJECT_COUNT];
    for (int i = 0; i < PV_OBJECT_COUNT; i++)
        objs[i] = pv_object_name(i);
    ImGui::Combo("object", &st->object, objs, PV_OBJECT_COUNT);
    ImGui::SliderFloat("shading rate", &st->shading_rate, 0.25f, 16.0f, "%.2f",
                       ImGuiSliderFlags_Logarithmic);
    ImGui::Separator();
    for (int i = 0; i < pv_shader_nparams(sh); i++) {
        pv_param *p = pv_shader_param(sh, i);
        ImGui::PushID(i);
        bool ch = false;
        if (!p->editable) {
            ImGui::TextDisabled("%s %s (not editable)", type_word(p->type), p->name);
        } else if (p->type == PV_T_FLOAT) {
            ch = ImGui::SliderFloat(p->name, &p->val[0], p->lo, p->hi);
        } else if (p->type == PV_T_COLOR) {
            ch = ImGui::ColorEdit3(p->name, p->val, ImGuiColorEditFlags_Float);
        } else if (p->type == PV_T_STRING) {
            ch = ImGui::InputText(p->name, p->sval, sizeof p->sval, ImGuiInputTextFlags_EnterReturnsTrue);
        } else if (p->nf == 3) {
            ch = ImGui::DragFloat3(p->name, p->val, 0.01f);
        } else {
            ImGui::TextDisabled("%s %s", type_word(p->type), p->name);
        }
        if (p->editable && ImGui::BeginPopupContextItem("reset")) { // right click on the widget
            if (ImGui::MenuItem("reset to default")) {
                std::memcpy(p->val, p->def, sizeof p->val);
                std::memcpy(p->sval, p->sdef, sizeof p->sval);
                ch = true;
            }
            ImGui::EndPopup();
        }
        if (ch)
            st->changed = 1;
        ImGui::PopID();
    }
    ImGui::Separator();
    if (ImGui::Button("reset"))
        st->reset = 1;
    ImGui::SameLine();
    if (ImGui::Button("print RIB")) {
        st->print_rib = 1;
        pv_shader_rib(sh, rib_line, sizeof rib_line);
    }
    if (rib_line[0])
        ImGui::TextWrapped("%s", rib_line);
    st->dragging = ImGui::IsAnyItemActive() ? 1 : 0;
    ImGui::End();
}

void pv_panel_render(void)
{
    ImGui::Render();
    ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
}

void pv_panel_shutdown(void)
{
    ImGui_ImplOpenGL2_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}
